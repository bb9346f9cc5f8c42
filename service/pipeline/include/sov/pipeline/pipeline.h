#pragma once
// \brief The outdoor pipeline of the paper (section 3) as a chain of budgeted stages:
// rectify -> disparity -> (egomotion, fusion, dynamics, segmentation: later stages).
// One Pipeline processes one frame at a time; the same object serves the daemon and replay.

#include <memory>
#include <optional>
#include <vector>

#include "sov/pipeline/disparity_stage.h"
#include "sov/stage/frames.h"
#include "sov/pipeline/rectify_stage.h"
#include "sov/stage/stage.h"
#include "sov/recording/calibration.h"
#include "sov/scene/scene_frame.h"

namespace sov::pipeline {

/// \brief Budgets and parameters of every stage (the paper's values are the defaults).
struct PipelineConfig {
  double rectify_budget_ms = 10.0;
  double disparity_budget_ms = 70.0;
  DisparityConfig disparity;
};

/// \brief What one frame produced.
struct PipelineOutput {
  scene::SceneFrame scene;
  DisparityFrame disparity;    ///< empty when the disparity stage did not run
  std::optional<MotionEstimate> motion;  ///< the egomotion stage's estimate, when it ran
  /// The camera's pose, the first frame being the world: the product of the motion estimates.
  Eigen::Isometry3d T_world_cam0 = Eigen::Isometry3d::Identity();
  cv::Mat fused_depth_m;  ///< CV_32F, the confident fused model in this frame; empty when not run
  std::size_t model_points = 0;  ///< points in the fused model after this frame
  std::optional<Error> error;  ///< the first stage failure of this frame, if any
};

class Pipeline {
 public:
  Pipeline(const recording::StereoCalibration& calib, const PipelineConfig& config);

  /// Runs every stage on the frame. A failing stage marks the frame "fault" and the stages after it
  /// are skipped; the result still carries the timings, so the log shows what happened.
  PipelineOutput process(const StereoFrame& frame);

  /// Every stage, in order, for counters and health.
  std::vector<const StageBase*> stages() const;

 private:
  StageRunner runner_;
  std::unique_ptr<RectifyStage> rectify_;
  std::unique_ptr<DisparityStage> disparity_;
};

}  // namespace sov::pipeline
