// Footprint metrics (hil/eval): the ground plane fit, the heading frame, the occupancy grid and
// precision / recall on hand-made grids.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "sov/eval/footprint_metrics.h"

namespace sov::eval {
namespace {

/// A camera `height` m above a ground pitched down by `pitch_deg` (the optical axis looks down).
GroundFrame pitched_ground(double height, double pitch_deg) {
  const double a = pitch_deg * 3.14159265358979323846 / 180.0;
  // Up in the camera frame of a camera pitched down by a: -y rotated towards -z.
  return GroundFrame::from_plane(Eigen::Vector3d(0, -std::cos(a), -std::sin(a)), height);
}

TEST(GroundFrame, IsTheHeadingFrameAtTheFootPoint) {
  const GroundFrame g = pitched_ground(1.5, 10);
  EXPECT_NEAR(g.d, 1.5, 1e-12);
  EXPECT_NEAR(g.up.norm(), 1.0, 1e-12);
  EXPECT_NEAR(g.forward.dot(g.up), 0.0, 1e-12);
  EXPECT_NEAR(g.right.x(), 1.0, 1e-12);
  EXPECT_NEAR(g.tilt_deg(), 10.0, 1e-9);
  const Eigen::Vector3d foot = -g.d * g.up;
  EXPECT_NEAR(g.height(foot), 0.0, 1e-12);
  EXPECT_NEAR(g.forward_m(foot), 0.0, 1e-12);
  // A point 3 m ahead on the ground, 1 m to the right, 0.5 m up.
  const Eigen::Vector3d X = foot + 3.0 * g.forward + 1.0 * g.right + 0.5 * g.up;
  EXPECT_NEAR(g.forward_m(X), 3.0, 1e-12);
  EXPECT_NEAR(g.lateral_m(X), 1.0, 1e-12);
  EXPECT_NEAR(g.height(X), 0.5, 1e-12);
}

TEST(GroundFrame, TheNormalIsTurnedTowardsTheCamera) {
  const GroundFrame g = GroundFrame::from_plane(Eigen::Vector3d(0, 2, 0), -3.0);  // y = 1.5, normal down
  EXPECT_NEAR(g.d, 1.5, 1e-12);
  EXPECT_NEAR(g.up.y(), -1.0, 1e-12);
}

TEST(FitGroundPlane, FindsAPlaneAmongOutliersAndABox) {
  const GroundFrame truth = pitched_ground(1.65, 4);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ahead(1.0, 30.0), side(-6.0, 6.0), noise(-0.02, 0.02);
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d foot = -truth.d * truth.up;
  for (int i = 0; i < 3000; ++i)  // the ground, 2 cm of noise
    points.push_back(foot + ahead(rng) * truth.forward + side(rng) * truth.right + noise(rng) * truth.up);
  std::uniform_real_distribution<double> wall_up(0.0, 3.0), wall_side(-2.0, 2.0);
  for (int i = 0; i < 1500; ++i)  // a wall 8 m ahead
    points.push_back(foot + 8.0 * truth.forward + wall_side(rng) * truth.right + wall_up(rng) * truth.up);
  std::uniform_real_distribution<double> box(-5.0, 5.0), far(0.5, 40.0);
  for (int i = 0; i < 1000; ++i) points.emplace_back(box(rng), box(rng), far(rng));  // scattered outliers

  const auto fit = fit_ground_plane(points);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->ground.d, 1.65, 0.01);
  EXPECT_LT(std::acos(std::min(1.0, fit->ground.up.dot(truth.up))) * 180.0 / 3.14159265358979323846, 0.2);
  EXPECT_NEAR(fit->ground.tilt_deg(), 4.0, 0.2);
  // Every ground point is within 5 cm; a few wall and scattered points are too.
  EXPECT_GE(fit->inliers, 3000u);
  EXPECT_LT(fit->inliers, 3200u);
}

TEST(FitGroundPlane, RefusesAPlaneTooFarFromLevel) {
  // Only a wall (normal along z): no ground within 30 deg of -y.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) points.emplace_back(-1.0 + 0.1 * i, -1.0 + 0.1 * j, 6.0);
  EXPECT_FALSE(fit_ground_plane(points).has_value());
  EXPECT_FALSE(fit_ground_plane({}).has_value());
}

TEST(PointsFromDisparity, BackProjectsTheMaskedPixels) {
  cv::Mat d = cv::Mat::zeros(3, 4, CV_32F);
  d.at<float>(2, 3) = 10.0f;  // z = 100 * 0.5 / 10 = 5 m
  d.at<float>(0, 0) = 20.0f;
  cv::Mat mask = cv::Mat::zeros(3, 4, CV_8U);
  mask.at<std::uint8_t>(2, 3) = 255;
  const auto all = points_from_disparity(d, 100.0, 1.0, 1.0, 0.5);
  EXPECT_EQ(all.size(), 2u);
  const auto masked = points_from_disparity(d, 100.0, 1.0, 1.0, 0.5, mask);
  ASSERT_EQ(masked.size(), 1u);
  EXPECT_NEAR(masked[0].z(), 5.0, 1e-12);
  EXPECT_NEAR(masked[0].x(), (3 - 1.0) * 5.0 / 100.0, 1e-12);
  EXPECT_NEAR(masked[0].y(), (2 - 1.0) * 5.0 / 100.0, 1e-12);
}

TEST(ObjectLabelMask, IsEveryObjectIdButNotGroundOrNone) {
  const cv::Mat labels = (cv::Mat_<std::uint16_t>(1, 5) << 0, 65535, 1, 65534, 7);
  const cv::Mat mask = object_label_mask(labels);
  ASSERT_EQ(mask.type(), CV_8UC1);
  const int expected[5] = {0, 0, 255, 255, 255};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(mask.at<std::uint8_t>(0, i), expected[i]) << i;
}

TEST(CountFootprints, BinsPointsInTheHeadingFrameInsideTheGridAndBand) {
  const GroundFrame g = GroundFrame::from_plane(Eigen::Vector3d(0, -1, 0), 1.6);  // ground at y = 1.6
  FootprintGrid grid;
  grid.forward_m = 2.0;
  grid.half_width_m = 1.0;
  grid.cell_m = 0.5;
  ASSERT_EQ(grid.rows(), 4);
  ASSERT_EQ(grid.cols(), 4);
  // (x, y, z) camera frame; height = 1.6 - y, forward = z, lateral = x.
  const std::vector<Eigen::Vector3d> points = {
      {-0.9, 1.0, 0.2},  // row 0, col 0, h 0.6
      {0.1, 1.0, 1.3},   // row 2, col 2
      {0.1, 1.0, 1.4},   // row 2, col 2
      {1.0, 1.0, 2.0},   // on the far and outer edges: the last row and column
      {1.1, 1.0, 1.0},   // outside laterally
      {0.0, 1.0, -0.1},  // behind
      {0.0, 1.55, 1.0},  // h 0.05: below the band
      {0.0, -1.0, 1.0},  // h 2.6: above the band
  };
  const cv::Mat c = count_footprints(points, g, grid, HeightBand{0.15, 2.2});
  ASSERT_EQ(c.type(), CV_32SC1);
  EXPECT_EQ(c.at<int>(0, 0), 1);
  EXPECT_EQ(c.at<int>(2, 2), 2);
  EXPECT_EQ(c.at<int>(3, 3), 1);
  EXPECT_EQ(cv::sum(c)[0], 4.0);
  // Without a band the low and the high point count too (both in row 2, col 2).
  EXPECT_EQ(count_footprints(points, g, grid).at<int>(2, 2), 4);

  const cv::Mat occ = occupied_cells(c, 2);
  EXPECT_EQ(cv::countNonZero(occ), 1);
  EXPECT_EQ(occ.at<std::uint8_t>(2, 2), 255);
}

cv::Mat grid_of(const std::vector<std::string>& rows) {
  cv::Mat m = cv::Mat::zeros(static_cast<int>(rows.size()), static_cast<int>(rows[0].size()), CV_8UC1);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c) m.at<std::uint8_t>(r, c) = rows[r][c] == '#' ? 255 : 0;
  return m;
}

TEST(ScoreFootprints, ExactCellsAndTheOneCellTolerance) {
  const cv::Mat gt = grid_of({
      "##.....",
      ".......",
      ".......",
      "......#",
  });
  const cv::Mat ours = grid_of({
      "#......",  // matches a gt cell
      "..#....",  // a neighbour of gt (0,1) diagonally: matched only with the tolerance
      ".......",
      "....#..",  // two cells from gt (3,6): unmatched even with the tolerance
  });
  const FootprintScore s = score_footprints(ours, gt);
  EXPECT_EQ(s.our_cells, 3);
  EXPECT_EQ(s.gt_cells, 3);
  EXPECT_EQ(s.our_matched, 1);
  EXPECT_EQ(s.gt_matched, 1);
  EXPECT_EQ(s.our_matched_tol, 2);
  EXPECT_EQ(s.gt_matched_tol, 2);  // (0,0) exactly, (0,1) by (1,2); (3,6) has none near
  EXPECT_DOUBLE_EQ(*s.precision(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.recall(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.precision_tol(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(*s.recall_tol(), 2.0 / 3.0);
}

TEST(ScoreFootprints, PrecisionAndRecallDifferAndEmptySidesHaveNoRatio) {
  const cv::Mat gt = grid_of({"####", "...."});
  const cv::Mat ours = grid_of({".#..", "...."});
  FootprintScore s = score_footprints(ours, gt);
  EXPECT_DOUBLE_EQ(*s.precision(), 1.0);
  EXPECT_DOUBLE_EQ(*s.recall(), 0.25);
  EXPECT_DOUBLE_EQ(*s.recall_tol(), 0.75);  // cells 0..2 touch our cell 1; cell 3 does not

  const cv::Mat none = cv::Mat::zeros(2, 4, CV_8UC1);
  const FootprintScore empty = score_footprints(none, gt);
  EXPECT_FALSE(empty.precision().has_value());
  EXPECT_DOUBLE_EQ(*empty.recall(), 0.0);
  EXPECT_FALSE(score_footprints(none, none).recall().has_value());

  s.add(empty);  // totals are sums of cells, not means of ratios
  EXPECT_EQ(s.gt_cells, 8);
  EXPECT_DOUBLE_EQ(*s.recall(), 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(*s.precision(), 1.0);
}

}  // namespace
}  // namespace sov::eval
