// Gyro integration between frames (internal API of sov_egomotion).

#include <gtest/gtest.h>

#include "gyro.h"

namespace sov::egomotion::detail {
namespace {

std::vector<recording::ImuSample> constant_rate(TimestampNs from, TimestampNs to, TimestampNs step,
                                                const Eigen::Vector3d& w) {
  std::vector<recording::ImuSample> out;
  for (TimestampNs t = from; t <= to; t += step)
    out.push_back({t, cv::Vec3d(w.x(), w.y(), w.z()), cv::Vec3d(0, 0, 9.81)});
  return out;
}

TEST(Gyro, ConstantRateIntegratesToRateTimesInterval) {
  const Eigen::Vector3d w(0.3, -0.2, 1.0);  // rad/s
  // Frames at 0 and 66.67 ms, samples every 5 ms from 5 ms: the last 1.67 ms is extrapolated.
  const auto samples = constant_rate(5'000'000, 65'000'000, 5'000'000, w);
  auto R = integrate_gyro(std::nullopt, samples, 0, 66'666'667, Eigen::Vector3d::Zero(), 50'000'000);
  ASSERT_TRUE(R.has_value());
  EXPECT_TRUE(so3_log(*R).isApprox(w * 0.066666667, 1e-6));
}

TEST(Gyro, BiasIsRemoved) {
  const Eigen::Vector3d w(0.0, 0.5, 0.0), bias(0.004, -0.003, 0.002);
  const auto samples = constant_rate(5'000'000, 100'000'000, 5'000'000, w + bias);
  auto R = integrate_gyro(std::nullopt, samples, 0, 100'000'000, bias, 50'000'000);
  ASSERT_TRUE(R.has_value());
  EXPECT_LT((so3_log(*R) - w * 0.1).norm(), 1e-9);
}

TEST(Gyro, NoSamplesOrAGapGivesNothing) {
  EXPECT_FALSE(integrate_gyro(std::nullopt, {}, 0, 66'666'667, Eigen::Vector3d::Zero(), 50'000'000));
  std::vector<recording::ImuSample> gap = {{10'000'000, {0, 0, 1}, {}}, {90'000'000, {0, 0, 1}, {}}};
  EXPECT_FALSE(integrate_gyro(std::nullopt, gap, 0, 100'000'000, Eigen::Vector3d::Zero(), 50'000'000));
}

TEST(Gyro, SampleBeforeTheIntervalSetsItsStartRate) {
  // The rate ramps linearly from 0 at t = 0 to 1 rad/s at 100 ms: trapezoids integrate it exactly.
  std::vector<recording::ImuSample> samples;
  for (int k = 1; k <= 20; ++k) samples.push_back({k * 5'000'000LL, {0, 0, k * 0.05}, {}});
  const recording::ImuSample before{0, {0, 0, 0}, {}};
  auto R = integrate_gyro(before, samples, 0, 100'000'000, Eigen::Vector3d::Zero(), 50'000'000);
  ASSERT_TRUE(R.has_value());
  EXPECT_NEAR(so3_log(*R).z(), 0.05, 1e-9);  // integral of t/0.1 over 0.1 s
}

}  // namespace
}  // namespace sov::egomotion::detail
