#pragma once
// \brief On-line rectification from the off-line calibration (the paper's section 3.2 (1)):
// distortion removal and row alignment with OpenCV's stereoRectify maps; the identity (no copy)
// when the recording is already rectified.

#include "sov/recording/calibration.h"
#include "sov/stage/frames.h"
#include "sov/stage/stage.h"

namespace sov::pipeline {

class RectifyStage final : public Stage<StereoFrame, RectifiedFrame> {
 public:
  RectifyStage(const recording::StereoCalibration& calib, double budget_ms);

  Result<RectifiedFrame> process(const StereoFrame& in) override;
  const RectifiedGeometry& geometry() const { return geometry_; }
  bool identity() const { return identity_; }

 private:
  bool identity_ = true;
  RectifiedGeometry geometry_;
  cv::Mat map0x_, map0y_, map1x_, map1y_;
};

}  // namespace sov::pipeline
