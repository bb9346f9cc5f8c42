#pragma once
// \brief The outdoor pipeline of the paper (section 3) as a chain of budgeted stages:
// rectify -> disparity -> egomotion -> dynamics -> fusion -> segmentation.
// One Pipeline processes one frame at a time; the same object serves the daemon and replay.

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "sov/egomotion/egomotion_stage.h"
#include "sov/fusion/fusion_stages.h"
#include "sov/pipeline/disparity_stage.h"
#include "sov/pipeline/rectify_stage.h"
#include "sov/recording/calibration.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_stage.h"
#include "sov/stage/frames.h"
#include "sov/stage/stage.h"

namespace sov::pipeline {

/// The fusion keeps its model this much deeper (m) than the scene's volume reaches ahead: a point
/// needs the fusion's min_confidence frames (5) before the segmentation sees it, 0.47 m of walking
/// at 1.4 m/s and 15 fps. With the same 5 m for both, an object entering the volume went undetected
/// for its first 4-6 frames: 123 of the 477 obstacles missed on the development seeds 31-33 were
/// 4.7 m away or more and had no detection at all. A whole metre (for the pitched head's
/// camera-frame box too) found as many, but let walls just beyond the volume in, measured inside
/// it by the stereo's +-0.26 m at 5 m: wall_shoreline dev seed 33 precision 0.85 at 1 m, 0.90 at
/// 0.5 m (0.90 without a margin).
inline constexpr float kFusionDepthMarginM = 0.5f;

/// The fusion's defaults with its model's box kFusionDepthMarginM deeper than a scene volume
/// forward_m ahead.
inline fusion::FusionConfig fusion_config_for(float forward_m) {
  fusion::FusionConfig c;
  c.voi.front_m = forward_m + kFusionDepthMarginM;
  return c;
}

/// \brief Budgets and parameters of every stage (the paper's values are the defaults). The stages
/// up to fusion share the 66 ms of a frame at 15 fps (1280x720 on the device's 2 cores; `sov-bench`
/// shows the medians and p95s against them); segmentation's 10 ms (issue 4) comes on top, so one
/// after another on one thread the six stages need 76 ms: 15 fps needs the stages overlapped on
/// threads (the daemon's, issue 8) or the budgets cut.
struct PipelineConfig {
  double rectify_budget_ms = 3.0;
  double disparity_budget_ms = 33.0;
  double egomotion_budget_ms = 12.0;
  double dynamics_budget_ms = 9.0;
  double fusion_budget_ms = 9.0;
  double segmentation_budget_ms = 10.0;
  DisparityConfig disparity;
  egomotion::EgomotionConfig egomotion;
  fusion::FusionConfig fusion = fusion_config_for(static_cast<float>(segmentation::SceneVolume{}.forward_m));
  segmentation::SegmentationConfig segmentation;
};

/// \brief Sets the volume of interest of every stage that has one: the fusion's camera-frame box
/// (kFusionDepthMarginM deeper) and the segmentation's heading-frame volume (5 m ahead and 2.5 m to
/// each side by default; 10 m is the other common setting).
void set_volume_of_interest(PipelineConfig& config, float forward_m, float half_width_m);

/// \brief What one frame produced.
struct PipelineOutput {
  scene::SceneFrame scene;
  DisparityFrame disparity;              ///< empty when the disparity stage did not run
  std::optional<MotionEstimate> motion;  ///< the egomotion stage's estimate, when it ran
  /// The camera's pose, the first frame being the world: the product of the motion estimates.
  Eigen::Isometry3d T_world_cam0 = Eigen::Isometry3d::Identity();
  cv::Mat dynamic;        ///< CV_8U, 255 = dynamic pixel; empty when the dynamics stage did not run
  cv::Mat fused_depth_m;  ///< CV_32F, the confident fused model in this frame; empty when not run
  std::vector<fusion::SegmentationPoint> points;  ///< the segmentation set (confident + dynamic)
  std::size_t model_points = 0;                   ///< points in the fused model after this frame
  /// CV_16U scene labels (sov/scene/labels.h) at input size; empty when segmentation did not run.
  cv::Mat labels;
  std::optional<Error> error;  ///< the first stage failure of this frame, if any
};

class Pipeline {
 public:
  Pipeline(const recording::StereoCalibration& calib, const PipelineConfig& config);

  /// Runs every stage on the frame. A failing stage marks the frame "fault"; the stages that need
  /// its output are skipped (a failed egomotion gives the fusion an untrusted motion, so the model
  /// restarts instead of fusing against a wrongly moved model). The result still carries the
  /// timings, so the log shows what happened.
  PipelineOutput process(const StereoFrame& frame);

  /// Every stage, in order, for counters and health.
  std::vector<const StageBase*> stages() const;

 private:
  StageRunner runner_;
  std::unique_ptr<RectifyStage> rectify_;
  std::unique_ptr<DisparityStage> disparity_;
  std::unique_ptr<egomotion::EgomotionStage> egomotion_;
  fusion::FusionStages fusion_;
  std::unique_ptr<segmentation::SegmentationStage> segmentation_;
  Eigen::Isometry3d T_world_cam0_ = Eigen::Isometry3d::Identity();
};

}  // namespace sov::pipeline
