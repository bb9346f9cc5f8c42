#pragma once
// \brief Dense disparity (the paper's section 3.2 (1); the paper used ELAS). The first baseline is
// OpenCV's semi-global matcher with a left-right consistency check and speckle removal; invalid
// pixels stay invalid (no hole filling: an invented depth could hide an obstacle).

#include <opencv2/calib3d.hpp>

#include "sov/stage/frames.h"
#include "sov/stage/stage.h"

namespace sov::pipeline {

struct DisparityConfig {
  /// Search range, a multiple of 16. 128 reaches 0.8 m on the device's rig (f*b = 105 px m) and 3 m
  /// on KITTI; a wider range costs time and, measured on KITTI, accuracy (more ambiguous matches).
  int num_disparities = 128;
  /// Match the left border too: the left image is padded by the search range (border replicated) so
  /// the leftmost columns get disparities instead of a blind band as wide as the range.
  bool pad_left_border = true;
  int block_size = 5;         ///< odd, matching window side in pixels
  int uniqueness_ratio = 10;  ///< percent margin of the best cost over the second best
  int speckle_window = 100;   ///< pixels: smaller disconnected blobs are removed
  int speckle_range = 2;      ///< disparity steps inside one blob
  int disp12_max_diff = 1;    ///< left-right consistency tolerance, pixels
  int pre_filter_cap = 63;
  bool three_way = true;  ///< SGBM_3WAY (3 directions, fast) instead of the 5-direction SGBM
};

class DisparityStage final : public Stage<RectifiedFrame, DisparityFrame> {
 public:
  DisparityStage(const DisparityConfig& config, double budget_ms);

  Result<DisparityFrame> process(const RectifiedFrame& in) override;
  int num_disparities() const { return num_disparities_; }

 private:
  int num_disparities_;
  bool pad_;
  cv::Ptr<cv::StereoSGBM> sgbm_;
  cv::Mat raw_, padded_left_, padded_right_;
};

/// uint16 PNG encoding of FORMATS.md: disparity * 256, 0 where there is none.
cv::Mat encode_disparity_u16(const cv::Mat& disparity_f32);

}  // namespace sov::pipeline
