#pragma once
// \brief The scene segmentation (the paper's section 3.3) as one budgeted stage (name
// "segmentation"): ground plane and ground pixels, negative obstacles, obstacles with classes and
// stable identities, and the best free direction, from the segmentation set of the fused model.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sov/fusion/fusion_stages.h"
#include "sov/recording/recording.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"
#include "sov/stage/frames.h"
#include "sov/stage/stage.h"

namespace sov::segmentation {

/// \brief What the stage reads of a frame. Only disparity is required; without the fused frame
/// the current disparity stands in for the segmentation set, without dynamics there is no
/// superpixel refinement, without motion no tracking across frames.
struct SegmentationInput {
  const pipeline::DisparityFrame* disparity = nullptr;     ///< CV_32F px at input size, with geometry
  const pipeline::MotionEstimate* motion = nullptr;        ///< T_curr_prev of this frame
  const fusion::FusedFrame* fused = nullptr;               ///< the segmentation set
  const fusion::DynamicMap* dynamics = nullptr;            ///< dynamic pixels and the superpixels
  const std::vector<recording::ImuSample>* imu = nullptr;  ///< this frame's IMU samples
};

/// \brief What segmentation found in a frame.
struct SegmentationFrame {
  TimestampNs t = 0;
  std::int64_t index = 0;
  std::optional<scene::GroundPlane> ground;
  std::vector<scene::SceneObject> objects;
  std::optional<scene::FreeSpace> free_space;
  /// CV_16U at the input size (sov/scene/labels.h): ground, object ids, none.
  cv::Mat labels;
  /// Counters of the frame, for diagnostics and tests.
  bool ground_measured = false;  ///< the plane comes from this frame's disparity (not predicted)
  bool used_cold_start = false;  ///< the current disparity stood in for the fused set
  std::size_t points = 0, ground_points = 0;
};

/// \brief Gravity-aware scene segmentation. `T_imu_cam0` (X_imu = T * X_cam0) places the IMU;
/// without it the gravity direction is not used. `image_size`, the input's size when known,
/// allocates and touches the frame's largest buffers at construction: the first frames then do
/// not page-fault them in (on the development machine some 30 ms of the first frame's budget).
class SegmentationStage final : public pipeline::Stage<SegmentationInput, SegmentationFrame> {
 public:
  SegmentationStage(const SegmentationConfig& config, const std::optional<cv::Matx44d>& T_imu_cam0,
                    double budget_ms, const cv::Size& image_size = {});
  ~SegmentationStage() override;
  Result<SegmentationFrame> process(const SegmentationInput& in) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sov::segmentation
