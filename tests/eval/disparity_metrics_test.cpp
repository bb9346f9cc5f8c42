#include <gtest/gtest.h>

#include "sov/eval/disparity_metrics.h"

namespace sov::eval {
namespace {

TEST(InterpolateBackground, FillsGapsWithTheSmallerNeighbourAndExtrapolatesEdges) {
  cv::Mat d = (cv::Mat_<float>(1, 7) << 0, 10, 0, 0, 4, 0, 0);
  cv::Mat f = interpolate_background(d);
  const float expected[7] = {10, 10, 4, 4, 4, 4, 4};
  for (int i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(f.at<float>(0, i), expected[i]) << i;
}

TEST(InterpolateBackground, EmptyRowsTakeTheirColumnNeighbours) {
  cv::Mat d = (cv::Mat_<float>(3, 2) << 0, 0, 5, 6, 0, 0);
  cv::Mat f = interpolate_background(d);
  EXPECT_FLOAT_EQ(f.at<float>(0, 0), 5);
  EXPECT_FLOAT_EQ(f.at<float>(2, 1), 6);
}

TEST(ScoreDisparity, CountsD1OutliersOnlyWhereGroundTruthExists) {
  cv::Mat gt = (cv::Mat_<float>(1, 5) << 10, 10, 100, 0, 50);
  // errors: 2 px (ok), 4 px on 10 (bad: > 3 px and > 5 %), 4 px on 100 (ok: 4 %), no gt, 10 px (bad)
  cv::Mat est = (cv::Mat_<float>(1, 5) << 12, 14, 104, 77, 60);
  DisparityScore s = score_disparity(gt, est);
  EXPECT_EQ(s.gt_pixels, 4);
  EXPECT_EQ(s.bad_pixels, 2);
  EXPECT_DOUBLE_EQ(s.d1(), 0.5);
  EXPECT_DOUBLE_EQ(s.density(), 1.0);
  EXPECT_DOUBLE_EQ(s.mean_abs_error, (2 + 4 + 4 + 10) / 4.0);
}

TEST(ScoreDisparity, AnEmptyEstimateIsAllWrong) {
  cv::Mat gt(4, 4, CV_32F, cv::Scalar(20));
  cv::Mat est(4, 4, CV_32F, cv::Scalar(0));
  EXPECT_DOUBLE_EQ(score_disparity(gt, est).d1(), 1.0);
  EXPECT_DOUBLE_EQ(score_disparity(gt, est).density(), 0.0);
}

}  // namespace
}  // namespace sov::eval
