#pragma once
// Dynamic measurements (the paper's section 3.2 (4)): a measurement is a dynamic candidate when its
// fusion with the model point on its pixel was attempted and failed, and that point was dynamic in
// the previous frame or the colour difference map is above a threshold there. The colour
// difference map (GlobalModel::colour_diff) compares the current image with the previous one
// remapped through the flow that the motion-compensated model predicts (each model point's pixel in
// the previous frame). A measurement well behind the point is an uncovered background, not a
// candidate (a refinement of the paper's rule: it keeps the trail of a moving person static).
// A measurement fused with a dynamic point that has not yet gained confidence still counts as
// dynamic. Superpixels then vote over their measurements with a model point: one
// with >= dynamic_vote of its measured pixels dynamic is dynamic as a whole, else static.

#include <vector>

#include <opencv2/core.hpp>

#include "sov/common/result.h"
#include "sov/fusion/fusion_stages.h"
#include "sov/fusion/global_model.h"
#include "superpixels.h"

namespace sov::fusion {

class DynamicsEstimator {
 public:
  explicit DynamicsEstimator(const FusionConfig& config);
  /// model.predict() must have run on this frame.
  Result<DynamicMap> estimate(const GlobalModel& model, const FusionInput& in);

  const GridSlic& superpixels() const { return slic_; }
  /// CV_8U of the last frame at the model's size: 255 where the measurement was a dynamic
  /// candidate (before the vote).
  const cv::Mat& candidates() const { return candidates_; }

 private:
  FusionConfig config_;
  SuperpixelParams slic_params_;
  GridSlic slic_;
  cv::Mat candidates_, voters_;
  std::vector<int> votes_, counts_;
  std::vector<int> col_label_;
  cv::Mat dynamic_out_;  ///< the last dynamic map handed out, reused once its consumer dropped it  ///< label
                         ///< column of each input column
};

}  // namespace sov::fusion
