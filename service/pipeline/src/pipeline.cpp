#include "sov/pipeline/pipeline.h"

namespace sov::pipeline {

void set_volume_of_interest(PipelineConfig& config, float forward_m, float half_width_m) {
  config.fusion.voi.front_m = forward_m + kFusionDepthMarginM;
  config.fusion.voi.left_m = half_width_m;
  config.fusion.voi.right_m = half_width_m;
  config.segmentation.voi.forward_m = forward_m;
  config.segmentation.voi.half_width_m = half_width_m;
}

Pipeline::Pipeline(const recording::StereoCalibration& calib, const PipelineConfig& config)
    : rectify_(std::make_unique<RectifyStage>(calib, config.rectify_budget_ms)),
      disparity_(std::make_unique<DisparityStage>(config.disparity, config.disparity_budget_ms)),
      egomotion_(std::make_unique<egomotion::EgomotionStage>(config.egomotion, calib.T_imu_cam0,
                                                             config.egomotion_budget_ms)),
      fusion_(fusion::make_fusion_stages(config.fusion, config.dynamics_budget_ms, config.fusion_budget_ms)),
      segmentation_(std::make_unique<segmentation::SegmentationStage>(
          config.segmentation, calib.T_imu_cam0, config.segmentation_budget_ms, calib.image_size())) {}

PipelineOutput Pipeline::process(const StereoFrame& frame) {
  PipelineOutput out;
  out.scene.t = frame.t;
  out.scene.frame = frame.index;
  FrameTimings timings;
  auto finish = [&]() {
    out.T_world_cam0 = T_world_cam0_;
    out.scene.stages_ms = std::move(timings.stages_ms);
    out.scene.health = timings.health;
    return std::move(out);
  };
  auto note = [&](const Error& e) {
    if (!out.error) out.error = e;
  };
  auto rectified = runner_.run(*rectify_, frame, timings);
  if (!rectified) {
    note(rectified.error());
    return finish();
  }
  auto disparity = runner_.run(*disparity_, *rectified, timings);
  if (!disparity) note(disparity.error());

  auto motion = runner_.run(*egomotion_, egomotion::EgomotionInput{&*rectified, &frame.imu}, timings);
  MotionEstimate m;
  if (motion) {
    m = *motion;
    out.motion = m;
  } else {
    note(motion.error());
    m.t = frame.t;
    m.index = frame.index;  // identity with confidence 0: nothing may trust it
  }
  T_world_cam0_ = T_world_cam0_ * m.T_curr_prev.inverse();
  if (!disparity) return finish();
  out.disparity = std::move(*disparity);

  const fusion::FusionInput in{&*rectified, &out.disparity, &m};
  auto dynamics = runner_.run(*fusion_.dynamics, in, timings);
  if (!dynamics) {
    note(dynamics.error());
    return finish();
  }
  auto fused = runner_.run(*fusion_.fusion, fusion::FusionStageInput{in, &*dynamics}, timings);
  if (!fused) {
    note(fused.error());
    return finish();
  }
  auto seg = runner_.run(*segmentation_,
                         segmentation::SegmentationInput{&out.disparity, &m, &*fused, &*dynamics, &frame.imu},
                         timings);
  if (seg) {
    out.scene.ground = seg->ground;
    out.scene.objects = std::move(seg->objects);
    out.scene.free_space = seg->free_space;
    out.labels = std::move(seg->labels);
  } else {
    note(seg.error());
  }
  out.dynamic = std::move(dynamics->dynamic);
  out.fused_depth_m = std::move(fused->depth_m);
  out.points = std::move(fused->points);
  out.model_points = fused->model_points;
  return finish();
}

std::vector<const StageBase*> Pipeline::stages() const {
  return {rectify_.get(),         disparity_.get(),     egomotion_.get(),
          fusion_.dynamics.get(), fusion_.fusion.get(), segmentation_.get()};
}

}  // namespace sov::pipeline
