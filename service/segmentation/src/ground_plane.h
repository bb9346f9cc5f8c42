#pragma once
// The ground plane of a frame from its disparity map: a V-disparity histogram whose rows follow
// the horizon given by the gravity direction (or the tracked plane), so head roll and pitch leave
// the ground a straight line through it; the line is found by voting, refined by least squares on
// the pixels within the inlier distance, and tracked: a plane that jumps from the prediction (the
// last plane moved by the camera's motion) is rejected and the prediction kept.

#include <optional>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "context.h"
#include "sov/segmentation/segmentation_config.h"
#include "sov/stage/frames.h"

namespace sov::segmentation {

/// \brief How the plane of a frame was decided.
enum class GroundSource { kNone, kMeasured, kPredicted };

struct GroundEstimate {
  std::optional<GroundModel> plane;
  GroundSource source = GroundSource::kNone;
  int inliers = 0;        ///< pixels of the histogram grid within inlier_m of the measured plane
  bool rejected = false;  ///< a measurement was made and failed the tracking checks
};

/// \brief Fits the plane of one disparity map (no tracking): the line of the gravity-aligned
/// V-disparity, then least squares. `up_prior` (unit, camera frame) sets the histogram's rows;
/// `narrow` says it is trustworthy (gravity or tracking), so only lines near it are searched.
std::optional<GroundModel> fit_ground_plane(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g,
                                            const Eigen::Vector3d& up_prior, bool narrow,
                                            const GroundConfig& config, int* inliers);

class GroundTracker {
 public:
  explicit GroundTracker(const GroundConfig& config) : config_(config) {}

  /// One frame: `down_cam` is gravity in the camera frame (unit) when known.
  GroundEstimate update(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g,
                        const std::optional<Eigen::Vector3d>& down_cam, const Eigen::Isometry3d& T_curr_prev,
                        double motion_confidence);

 private:
  GroundConfig config_;
  std::optional<GroundModel> last_;
  int predicted_frames_ = 0;
};

}  // namespace sov::segmentation
