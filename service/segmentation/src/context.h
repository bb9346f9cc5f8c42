#pragma once
// The data every part of the segmentation reads in a frame: the geometry, the segmentation set
// with each point's height above the ground and ground label, the superpixels and the motion.
// Internal to the component.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sov/fusion/fusion_stages.h"
#include "sov/scene/scene_frame.h"
#include "sov/scene/volume_of_interest.h"
#include "sov/segmentation/segmentation_config.h"
#include "sov/stage/frames.h"

namespace sov::segmentation {

/// \brief The ground plane of a frame with its heading frame at the camera's foot point.
struct GroundModel {
  Eigen::Vector3d up = -Eigen::Vector3d::UnitY();  ///< unit normal, up (towards the camera)
  double d = 1.6;                                  ///< up . X + d = 0 on the ground: the camera's height (m)
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ();  ///< optical axis projected on the ground, unit
  Eigen::Vector3d right = Eigen::Vector3d::UnitX();    ///< forward x up

  double height(const Eigen::Vector3d& X) const { return up.dot(X) + d; }
  float height(const Eigen::Vector3f& X) const {
    return static_cast<float>(up.x()) * X.x() + static_cast<float>(up.y()) * X.y() +
           static_cast<float>(up.z()) * X.z() + static_cast<float>(d);
  }
  /// Builds forward and right from up.
  void complete_frame();
  /// The plane in the scene log's terms (normal up, d = camera height).
  scene::GroundPlane plane() const {
    scene::GroundPlane p;
    for (int k = 0; k < 3; ++k) p.normal[k] = up[k];
    p.d = d;
    p.camera_height_m = d;
    return p;
  }
  /// Membership in the VOI above this plane (the simulator's and the evaluation's definition).
  scene::VoiMembership volume(const SceneVolume& voi) const { return scene::VoiMembership(plane(), voi); }
};

/// \brief The segmentation set of a frame, as arrays, with what the ground step found.
struct FrameContext {
  pipeline::RectifiedGeometry geometry;  ///< of the input (full) resolution
  const cv::Mat* disparity = nullptr;    ///< CV_32F px at input size, <= 0 none
  /// The points: camera frame, pixel and pixel_prev at input size, confidence, dynamic flag.
  /// pixel_prev (where the point was in the previous frame) is how labels travel with the 3-D
  /// points from frame to frame.
  const std::vector<fusion::SegmentationPoint>* points = nullptr;
  std::optional<GroundModel> ground;
  std::vector<float> height;            ///< per point: height above the ground (m); 0 without ground
  std::vector<std::uint8_t> is_ground;  ///< per point: 1 ground
  std::vector<std::uint8_t> in_voi;     ///< per point: 1 inside the VOI (all 1 without ground)
  /// CV_32S superpixel labels at input size / superpixel_scale (empty: no superpixels).
  cv::Mat superpixels;
  int superpixel_scale = 1;
  int superpixel_count = 0;
  /// X_curr = T_curr_prev * X_prev; identity with confidence 0 when unknown.
  Eigen::Isometry3d T_curr_prev = Eigen::Isometry3d::Identity();
  double motion_confidence = 0;
  /// The previous frame's labels (CV_16U, input size, sov/scene/labels.h), empty on the first frame.
  const cv::Mat* previous_labels = nullptr;

  int superpixel_of(const cv::Point2i& px) const {
    return superpixels.at<int>(std::min(px.y / superpixel_scale, superpixels.rows - 1),
                               std::min(px.x / superpixel_scale, superpixels.cols - 1));
  }
};

/// \brief FrameContext::superpixel_of without its two divisions a pixel (a third of a point's label
/// vote when the scale is a variable): each image row's superpixel row and each image column's
/// superpixel column, built once a frame. The same superpixel as superpixel_of for every pixel.
class SuperpixelLookup {
 public:
  /// Needs ctx.superpixels non-empty; ctx must outlive the lookup.
  explicit SuperpixelLookup(const FrameContext& ctx) : ctx_(ctx) {
    const int w = ctx.geometry.size.width, h = ctx.geometry.size.height;
    cols_.resize(static_cast<std::size_t>(std::max(0, w)));
    rows_.resize(static_cast<std::size_t>(std::max(0, h)));
    for (int u = 0; u < w; ++u)
      cols_[static_cast<std::size_t>(u)] = std::min(u / ctx.superpixel_scale, ctx.superpixels.cols - 1);
    for (int v = 0; v < h; ++v)
      rows_[static_cast<std::size_t>(v)] =
          ctx.superpixels.ptr<int>(std::min(v / ctx.superpixel_scale, ctx.superpixels.rows - 1));
  }
  int of(const cv::Point2i& px) const {
    if (px.x < 0 || px.y < 0 || px.x >= static_cast<int>(cols_.size()) ||
        px.y >= static_cast<int>(rows_.size())) {
      return ctx_.superpixel_of(px);  // outside the image: the plain formula, whatever it gives
    }
    return rows_[static_cast<std::size_t>(px.y)][cols_[static_cast<std::size_t>(px.x)]];
  }
  /// The superpixel labels along image row v (index them with column()); v inside the image.
  const int* row(int v) const { return rows_[static_cast<std::size_t>(v)]; }
  /// The superpixel column of image column u (inside the image).
  int column(int u) const { return cols_[static_cast<std::size_t>(u)]; }

 private:
  const FrameContext& ctx_;
  std::vector<int> cols_;
  std::vector<const int*> rows_;
};

/// \brief Object identifiers, unique over the stage's life (1..65534, then they wrap).
class IdAllocator {
 public:
  int next() {
    const int id = next_;
    next_ = next_ >= 65534 ? 1 : next_ + 1;
    return id;
  }

 private:
  int next_ = 1;
};

}  // namespace sov::segmentation
