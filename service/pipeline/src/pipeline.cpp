#include "sov/pipeline/pipeline.h"

namespace sov::pipeline {

Pipeline::Pipeline(const recording::StereoCalibration& calib, const PipelineConfig& config)
    : rectify_(std::make_unique<RectifyStage>(calib, config.rectify_budget_ms)),
      disparity_(std::make_unique<DisparityStage>(config.disparity, config.disparity_budget_ms)) {}

PipelineOutput Pipeline::process(const StereoFrame& frame) {
  PipelineOutput out;
  out.scene.t = frame.t;
  out.scene.frame = frame.index;
  FrameTimings timings;
  auto finish = [&]() {
    out.scene.stages_ms = std::move(timings.stages_ms);
    out.scene.health = timings.health;
    return std::move(out);
  };
  auto rectified = runner_.run(*rectify_, frame, timings);
  if (!rectified) {
    out.error = rectified.error();
    return finish();
  }
  auto disparity = runner_.run(*disparity_, *rectified, timings);
  if (!disparity) {
    out.error = disparity.error();
    return finish();
  }
  out.disparity = std::move(*disparity);
  return finish();
}

std::vector<const StageBase*> Pipeline::stages() const {
  return {rectify_.get(), disparity_.get()};
}

}  // namespace sov::pipeline
