#pragma once
// \brief The volume of interest (VOI): the part of the world the scene model describes. A box in
// the heading frame at the camera's foot point on the ground (forward = the optical axis projected
// on the ground plane, up = the ground normal). The simulator's ground truth lists what is inside it
// and the scene evaluation scores inside it (hil/sim/README.md, "Ground truth").

#include <cmath>

#include "sov/scene/scene_frame.h"

namespace sov::scene {

struct VolumeOfInterest {
  double forward_m = 5.0;     ///< 0..forward_m ahead
  double half_width_m = 2.5;  ///< +-half_width_m sideways
  double up_m = 2.2;          ///< up to up_m above the ground
  double down_m = 2.0;        ///< down to down_m below it
};

/// \brief Membership of camera-frame points in the VOI above a ground plane; one definition for the
/// simulator's ground truth and the evaluation. A plane without a normal contains nothing.
class VoiMembership {
 public:
  VoiMembership(const GroundPlane& ground, const VolumeOfInterest& voi) : voi_(voi) {
    const double n = std::sqrt(ground.normal[0] * ground.normal[0] + ground.normal[1] * ground.normal[1] +
                               ground.normal[2] * ground.normal[2]);
    if (!(n > 0)) return;
    for (int k = 0; k < 3; ++k) up_[k] = ground.normal[k] / n;
    d_ = ground.d / n;
    // forward = z minus its part along up, normalised; right = forward x up
    double f[3] = {-up_[2] * up_[0], -up_[2] * up_[1], 1 - up_[2] * up_[2]};
    const double fn = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    if (!(fn > 0)) return;  // looking straight down or up: no heading
    for (int k = 0; k < 3; ++k) forward_[k] = f[k] / fn;
    right_[0] = forward_[1] * up_[2] - forward_[2] * up_[1];
    right_[1] = forward_[2] * up_[0] - forward_[0] * up_[2];
    right_[2] = forward_[0] * up_[1] - forward_[1] * up_[0];
    valid_ = true;
  }
  /// Whether the camera-frame point (x, y, z) is inside.
  bool contains(double x, double y, double z) const {
    if (!valid_) return false;
    const double height = up_[0] * x + up_[1] * y + up_[2] * z + d_;
    const double forward = forward_[0] * x + forward_[1] * y + forward_[2] * z;
    const double lateral = right_[0] * x + right_[1] * y + right_[2] * z;
    return forward >= 0 && forward <= voi_.forward_m && std::abs(lateral) <= voi_.half_width_m &&
           height >= -voi_.down_m && height <= voi_.up_m;
  }

 private:
  VolumeOfInterest voi_;
  double up_[3] = {0, 0, 0}, forward_[3] = {0, 0, 0}, right_[3] = {0, 0, 0}, d_ = 0;
  bool valid_ = false;
};

}  // namespace sov::scene
