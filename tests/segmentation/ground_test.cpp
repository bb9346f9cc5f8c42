// The ground plane from a disparity map (gravity-aligned V-disparity, least squares, tracking),
// the gravity filter, and the ground labels grown over superpixels.

#include <cmath>
#include <optional>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "ground_labels.h"
#include "ground_plane.h"
#include "sov/scene/labels.h"
#include "sov/segmentation/gravity.h"

namespace sov::segmentation {
namespace {

constexpr double kPi = 3.14159265358979323846;

pipeline::RectifiedGeometry geometry() {
  pipeline::RectifiedGeometry g;
  g.f_px = 700;
  g.cx = 640;
  g.cy = 360;
  g.baseline_m = 0.15;
  g.size = {1280, 720};
  return g;
}

/// The up direction of a camera pitched down by `pitch` and rolled by `roll` (radians), camera
/// frame (x right, y down, z forward).
Eigen::Vector3d up_of(double pitch, double roll) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return R * -Eigen::Vector3d::UnitY();
}

/// Disparity of the plane up . X + h = 0 on every pixel whose ray hits it in front, plus an
/// optional box face: a fronto-parallel rectangle at depth box_z (disparity f b / box_z).
cv::Mat plane_disparity(const pipeline::RectifiedGeometry& g, const Eigen::Vector3d& up, double h,
                        cv::Rect box = {}, double box_z = 0) {
  cv::Mat d(g.size, CV_32FC1, cv::Scalar(0));
  const double fb = g.f_px * g.baseline_m;
  for (int v = 0; v < d.rows; ++v) {
    for (int u = 0; u < d.cols; ++u) {
      const Eigen::Vector3d r((u + 0.5 - g.cx) / g.f_px, (v + 0.5 - g.cy) / g.f_px, 1.0);
      const double q = up.dot(r);  // ground: z = -h / q, in front when q < 0
      if (q < -1e-3) {
        const double z = -h / q;
        if (z < 40) d.at<float>(v, u) = static_cast<float>(fb / z);
      }
      if (box.contains({u, v})) d.at<float>(v, u) = static_cast<float>(fb / box_z);
    }
  }
  return d;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / kPi;
}

TEST(GroundPlane, RecoversAPitchedAndRolledGroundWithTheGravityPrior) {
  const auto g = geometry();
  const Eigen::Vector3d up = up_of(13 * kPi / 180, 4 * kPi / 180);
  const cv::Mat d = plane_disparity(g, up, 1.62);
  // The prior is gravity with a 1.5 degree error, as a walking head's filter gives.
  const Eigen::Vector3d prior = Eigen::AngleAxisd(1.5 * kPi / 180, Eigen::Vector3d::UnitZ()) * up;
  int inliers = 0;
  auto plane = fit_ground_plane(d, g, prior, true, GroundConfig{}, &inliers);
  ASSERT_TRUE(plane.has_value());
  EXPECT_LT(angle_deg(plane->up, up), 0.05);
  EXPECT_NEAR(plane->d, 1.62, 0.005);
  EXPECT_GT(inliers, 10000);
  // The heading frame: forward is horizontal and right-handed with up.
  EXPECT_NEAR(plane->forward.dot(plane->up), 0.0, 1e-9);
  EXPECT_NEAR(plane->right.dot(plane->up), 0.0, 1e-9);
  EXPECT_GT(plane->forward.z(), 0.9);
}

TEST(GroundPlane, FindsAPitchedGroundWithoutAPrior) {
  const auto g = geometry();
  const Eigen::Vector3d up = up_of(12 * kPi / 180, 0);
  auto plane = fit_ground_plane(plane_disparity(g, up, 1.55), g, -Eigen::Vector3d::UnitY(), false,
                                GroundConfig{}, nullptr);
  ASSERT_TRUE(plane.has_value());
  EXPECT_LT(angle_deg(plane->up, up), 0.05);
  EXPECT_NEAR(plane->d, 1.55, 0.005);
}

TEST(GroundPlane, ABoxInFrontDoesNotMoveThePlane) {
  const auto g = geometry();
  const Eigen::Vector3d up = up_of(12 * kPi / 180, 2 * kPi / 180);
  // A large box face 2.5 m ahead covering a third of the ground's rows.
  const cv::Mat d = plane_disparity(g, up, 1.6, cv::Rect(300, 300, 600, 300), 2.5);
  auto plane = fit_ground_plane(d, g, up, true, GroundConfig{}, nullptr);
  ASSERT_TRUE(plane.has_value());
  EXPECT_LT(angle_deg(plane->up, up), 0.05);
  EXPECT_NEAR(plane->d, 1.6, 0.005);
}

TEST(GroundPlane, NoGroundInAnEmptyOrWallOnlyMap) {
  const auto g = geometry();
  cv::Mat empty(g.size, CV_32FC1, cv::Scalar(0));
  EXPECT_FALSE(fit_ground_plane(empty, g, -Eigen::Vector3d::UnitY(), false, GroundConfig{}, nullptr));
  cv::Mat wall(g.size, CV_32FC1, cv::Scalar(30.0));  // a fronto-parallel wall 3.5 m ahead
  EXPECT_FALSE(fit_ground_plane(wall, g, -Eigen::Vector3d::UnitY(), false, GroundConfig{}, nullptr));
}

TEST(GroundPlane, TheSamePlaneOnOneThreadAndOnSeveral) {
  // The grid's samples and the vote run in chunks on OpenCV's workers: the plane and its inliers
  // must not depend on how many there are. A noisy map with a box, with and without the prior.
  const auto g = geometry();
  const Eigen::Vector3d up = up_of(12 * kPi / 180, 3 * kPi / 180);
  cv::Mat d = plane_disparity(g, up, 1.6, cv::Rect(300, 300, 500, 250), 2.8);
  cv::Mat noise(d.size(), CV_32FC1);
  cv::theRNG().state = 7;
  cv::randn(noise, 0.0, 0.3);
  d += noise;
  struct Fit {
    std::optional<GroundModel> plane;
    int inliers = 0;
  };
  auto fit = [&](int threads, bool narrow) {
    const int before = cv::getNumThreads();
    cv::setNumThreads(threads);
    Fit f;
    f.plane =
        fit_ground_plane(d, g, narrow ? up : -Eigen::Vector3d::UnitY(), narrow, GroundConfig{}, &f.inliers);
    cv::setNumThreads(before);
    return f;
  };
  for (bool narrow : {true, false}) {
    const Fit one = fit(1, narrow), several = fit(4, narrow);
    ASSERT_TRUE(one.plane.has_value()) << narrow;
    ASSERT_TRUE(several.plane.has_value()) << narrow;
    EXPECT_GT(one.inliers, 10000) << narrow;
    EXPECT_EQ(one.inliers, several.inliers) << narrow;
    EXPECT_EQ(one.plane->d, several.plane->d) << narrow;
    EXPECT_EQ(one.plane->up, several.plane->up) << narrow;
  }
}

TEST(GroundPlane, TheSamePlaneWithTheBuffersOfAnotherFit) {
  // GroundTracker keeps the fit's buffers from frame to frame: a fit after one of another map (a
  // wider search, another plane, more samples) gives the plane and inliers of a fit with its own.
  const auto g = geometry();
  const Eigen::Vector3d up = up_of(12 * kPi / 180, 3 * kPi / 180);
  const cv::Mat d = plane_disparity(g, up, 1.6, cv::Rect(300, 300, 500, 250), 2.8);
  const cv::Mat other = plane_disparity(g, up_of(-5 * kPi / 180, 0), 1.3);
  for (bool narrow : {true, false}) {
    const Eigen::Vector3d prior = narrow ? up : -Eigen::Vector3d::UnitY();
    int fresh_inliers = 0, kept_inliers = 0, other_inliers = 0;
    const auto fresh = fit_ground_plane(d, g, prior, narrow, GroundConfig{}, &fresh_inliers);
    GroundFitBuffers buffers;
    ASSERT_TRUE(fit_ground_plane(other, g, -Eigen::Vector3d::UnitY(), false, GroundConfig{}, &other_inliers,
                                 &buffers));
    ASSERT_GT(other_inliers, 10000);
    const auto kept = fit_ground_plane(d, g, prior, narrow, GroundConfig{}, &kept_inliers, &buffers);
    ASSERT_TRUE(fresh.has_value()) << narrow;
    ASSERT_TRUE(kept.has_value()) << narrow;
    EXPECT_GT(fresh_inliers, 10000) << narrow;
    EXPECT_EQ(kept_inliers, fresh_inliers) << narrow;
    EXPECT_EQ(kept->d, fresh->d) << narrow;
    EXPECT_EQ(kept->up, fresh->up) << narrow;
  }
}

TEST(GroundTracker, KeepsThePredictionWhenAMeasurementJumpsAndFollowsTheMotion) {
  const auto g = geometry();
  const Eigen::Vector3d up = up_of(12 * kPi / 180, 0);
  GroundTracker tracker{GroundConfig{}};
  const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
  auto first = tracker.update(plane_disparity(g, up, 1.6), g, -up, still, 1.0);
  ASSERT_EQ(first.source, GroundSource::kMeasured);
  // A frame whose disparity shows a surface 40 cm higher (a table, a bench): rejected.
  auto jump = tracker.update(plane_disparity(g, up, 1.2), g, -up, still, 1.0);
  EXPECT_EQ(jump.source, GroundSource::kPredicted);
  EXPECT_TRUE(jump.rejected);
  ASSERT_TRUE(jump.plane.has_value());
  EXPECT_NEAR(jump.plane->d, 1.6, 0.01);
  // The camera rises 5 cm (X_curr = X_prev - 0.05 up... in camera terms T_curr_prev moves points
  // down): the prediction follows, and the matching measurement is accepted.
  Eigen::Isometry3d rise = Eigen::Isometry3d::Identity();
  rise.translation() = -0.05 * up;  // points move down relative to a camera that went up
  auto moved = tracker.update(plane_disparity(g, up, 1.65), g, -up, rise, 1.0);
  EXPECT_EQ(moved.source, GroundSource::kMeasured);
  ASSERT_TRUE(moved.plane.has_value());
  EXPECT_NEAR(moved.plane->d, 1.65, 0.01);
}

TEST(GroundTracker, RejectsAPlaneFarFromLevel) {
  const auto g = geometry();
  const Eigen::Vector3d up = up_of(12 * kPi / 180, 0);
  GroundTracker tracker{GroundConfig{}};
  // Gravity says the true up is 15 degrees away: that surface is a steep slope, not the ground.
  const Eigen::Vector3d gravity_up = Eigen::AngleAxisd(15 * kPi / 180, Eigen::Vector3d::UnitZ()) * up;
  auto e = tracker.update(plane_disparity(g, up, 1.6), g, -gravity_up, Eigen::Isometry3d::Identity(), 1.0);
  EXPECT_FALSE(e.plane.has_value());
}

TEST(Gravity, ConvergesToGravityWhileWalkingAccelerationsAverageOut) {
  GravityEstimator est(1.0);
  // IMU at rest but shaken vertically and sideways as a walking head is (+-2.4 m/s^2 at the step
  // frequency 2 Hz, +-0.8 m/s^2 at the stride frequency 1 Hz), tilted so that gravity is along
  // (0.2, 0, -1) normalised in the IMU frame; 200 Hz for 10 s. The filter (tau 1 s) passes 16 %
  // of the 1 Hz sway: 0.8 * 0.16 / 9.81 rad = 0.7 deg, plus a little of the bob. The ground search
  // needs the prior within the V-disparity's narrow intercept range, +-3 px = 1.6 deg at 1.6 m.
  const Eigen::Vector3d down = Eigen::Vector3d(0.2, 0, -1).normalized();
  double worst = 0, sum = 0;
  int n = 0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k / 200.0;
    const Eigen::Vector3d shake(0.8 * std::sin(2 * kPi * 1.0 * t), 0, 2.4 * std::sin(2 * kPi * 2.0 * t));
    const Eigen::Vector3d f = -9.81 * down + shake;
    recording::ImuSample s;
    s.t = static_cast<TimestampNs>(1'000'000'000LL + k * 5'000'000LL);
    s.accel = cv::Vec3d(f.x(), f.y(), f.z());
    s.gyro = cv::Vec3d(0, 0, 0);
    est.add(s);
    if (t >= 5.0) {
      const double e = angle_deg(*est.down_imu(), down);
      worst = std::max(worst, e), sum += e, ++n;
    }
  }
  EXPECT_LT(worst, 1.6);
  EXPECT_LT(sum / n, 1.0);
  EXPECT_GT(est.settled_s(), 9.0);
}

TEST(Gravity, TheGyroCarriesTheDirectionThroughATurn) {
  GravityEstimator est(1.0);
  // A 90 degree roll in 1 s about x: gravity turns from -z to +y... in the body, against the turn.
  Eigen::Vector3d down(0, 0, -1);
  const double w = kPi / 2;  // rad/s about x
  for (int k = 0; k <= 200; ++k) {
    recording::ImuSample s;
    s.t = static_cast<TimestampNs>(1'000'000'000LL + k * 5'000'000LL);
    const Eigen::Vector3d d_body = Eigen::AngleAxisd(-w * k / 200.0, Eigen::Vector3d::UnitX()) * down;
    const Eigen::Vector3d f = -9.81 * d_body;
    s.accel = cv::Vec3d(f.x(), f.y(), f.z());
    s.gyro = cv::Vec3d(w, 0, 0);
    est.add(s);
  }
  const Eigen::Vector3d expected = Eigen::AngleAxisd(-kPi / 2, Eigen::Vector3d::UnitX()) * down;
  EXPECT_LT(angle_deg(*est.down_imu(), expected), 0.5);
}

/// A frame of geometry() over level ground 1.6 m below a level camera.
FrameContext level_ground_context() {
  FrameContext ctx;
  ctx.geometry = geometry();
  GroundModel gm;
  gm.up = -Eigen::Vector3d::UnitY();
  gm.d = 1.6;
  gm.complete_frame();
  ctx.ground = gm;
  return ctx;
}

TEST(GroundLabels, PointsWithinTheBandAreGroundAndGrowOverGroundSuperpixels) {
  const auto g = geometry();
  FrameContext ctx = level_ground_context();
  // Two superpixels (left and right half, at scale 8): the left has 8 ground points and 2 points
  // 0.2 m up (grown to ground: the superpixel votes ground, they are within grow_max); the right
  // has a pole: 10 points 0.2-2 m up and 2 on the ground (it stays obstacle).
  std::vector<fusion::SegmentationPoint> pts;
  auto add = [&](double x, double height, double z, int u) {
    fusion::SegmentationPoint p;
    p.p_cam = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(1.6 - height), static_cast<float>(z));
    p.pixel = {u, 600};
    pts.push_back(p);
  };
  for (int i = 0; i < 8; ++i) add(-1, 0.02 * (i % 3), 3, 100 + i);
  add(-1, 0.2, 3, 120), add(-1, 0.22, 3, 121);
  for (int i = 0; i < 10; ++i) add(1, 0.2 + 0.2 * i, 3, 1000 + i);
  add(1, 0.0, 3, 1020), add(1, 0.05, 3, 1021);
  ctx.points = &pts;
  ctx.superpixels = cv::Mat(90, 160, CV_32SC1, cv::Scalar(0));
  ctx.superpixels(cv::Rect(80, 0, 80, 90)).setTo(1);
  ctx.superpixel_scale = 8;
  ctx.superpixel_count = 2;
  const auto sp = label_ground_points(ctx, GroundConfig{}, SceneVolume{});
  ASSERT_EQ(sp.size(), 2u);
  EXPECT_EQ(sp[0], 1);
  EXPECT_EQ(sp[1], 0);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(ctx.is_ground[static_cast<std::size_t>(i)], 1) << i;
  for (int i = 10; i < 20; ++i) EXPECT_EQ(ctx.is_ground[static_cast<std::size_t>(i)], 0) << i;
  EXPECT_EQ(ctx.is_ground[20], 1);
  EXPECT_NEAR(ctx.height[12], 0.6, 1e-5);
  cv::Mat labels = cv::Mat::zeros(g.size, CV_16UC1), loose;
  paint_ground(ctx, sp, GroundConfig{}, labels, loose);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 100), scene::kLabelGround);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 1003), scene::kLabelNone);
  // The points 0.2 m up are ground for the obstacles but outside the label band (0.075 m up at
  // 3 m): painted loose; one of them taken by an object's foot keeps the object's id.
  EXPECT_EQ(labels.at<std::uint16_t>(600, 120), scene::kLabelGround);
  EXPECT_EQ(loose.at<std::uint8_t>(600, 120), 1);
  EXPECT_EQ(loose.at<std::uint8_t>(600, 100), 0);
  labels.at<std::uint16_t>(600, 121) = 7;
  drop_loose_ground(labels, loose);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 100), scene::kLabelGround);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 120), scene::kLabelNone);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 121), 7);
}

TEST(GroundLabels, ASuperpixelWhosePointsLieBelowThePlaneIsALowerSurfaceNotGround) {
  // Three superpixels (thirds of the image, scale 8): the pavement; a kerb's road 12 cm down
  // (every point within inlier_m and, 4 m ahead, within the label band); and pavement with a
  // few low points (stereo noise): only the road is a lower surface.
  const auto g = geometry();
  FrameContext ctx = level_ground_context();
  std::vector<fusion::SegmentationPoint> pts;
  auto add = [&](double height, int u) {
    fusion::SegmentationPoint p;
    p.p_cam = Eigen::Vector3f(0, static_cast<float>(1.6 - height), 4.0f);
    p.pixel = {u, 600};
    p.confidence = 5;  // confirmed by the fusion
    pts.push_back(p);
  };
  for (int i = 0; i < 10; ++i) add(0.01 * (i % 3) - 0.01, 100 + 4 * i);   // pavement
  for (int i = 0; i < 10; ++i) add(-0.12 + 0.01 * (i % 3), 500 + 4 * i);  // the road
  for (int i = 0; i < 10; ++i) add(i < 3 ? -0.09 : 0.0, 900 + 4 * i);     // noisy pavement
  ctx.points = &pts;
  ctx.superpixels = cv::Mat(90, 160, CV_32SC1, cv::Scalar(0));
  ctx.superpixels(cv::Rect(53, 0, 53, 90)).setTo(1);
  ctx.superpixels(cv::Rect(106, 0, 54, 90)).setTo(2);
  ctx.superpixel_scale = 8;
  ctx.superpixel_count = 3;
  const GroundConfig config;
  ASSERT_TRUE(LabelBand(config, 1.6, g).contains(-0.12f, 4.0f)) << "pixel by pixel the road is ground";
  const auto sp = label_ground_points(ctx, config, SceneVolume{});
  ASSERT_EQ(sp.size(), 3u);
  EXPECT_EQ(sp[0], kSuperpixelGround);
  EXPECT_EQ(sp[1], kSuperpixelLower);
  EXPECT_EQ(sp[2], kSuperpixelGround);
  // The road's points stay ground for the obstacles (no obstacle) ...
  for (int i = 10; i < 20; ++i) EXPECT_EQ(ctx.is_ground[static_cast<std::size_t>(i)], 1) << i;
  // ... but none of its pixels is painted ground; the pavement's are, the noisy one's too.
  cv::Mat labels = cv::Mat::zeros(g.size, CV_16UC1), loose;
  paint_ground(ctx, sp, config, labels, loose);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 104), scene::kLabelGround);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 904), scene::kLabelGround);
  EXPECT_EQ(labels.at<std::uint16_t>(600, 900), scene::kLabelGround);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(labels.at<std::uint16_t>(600, 500 + 4 * i), scene::kLabelNone) << i;
  // The same points in the cold start (one frame's disparity, not confirmed): no lower surface.
  for (auto& p : pts) p.confidence = 1;
  const auto cold = label_ground_points(ctx, config, SceneVolume{});
  EXPECT_EQ(cold[1], kSuperpixelGround);
}

TEST(GroundLabels, TheLabelBandIsNarrowerThanTheInlierBandAndWidensWithTheDisparityError) {
  const GroundConfig c;
  pipeline::RectifiedGeometry g = geometry();  // 1 px of disparity: 1.5 cm of height a metre at 1.6 m
  const LabelBand band(c, 1.6, g);
  // A box's foot 10 cm up and a kerb's road 12 cm down are no ground near by ...
  EXPECT_FALSE(band.contains(0.10f, 1.5f));
  EXPECT_FALSE(band.contains(-0.12f, 1.5f));
  EXPECT_TRUE(band.contains(0.04f, 1.5f));
  EXPECT_TRUE(band.contains(-0.08f, 1.5f));
  // ... while the ground's noise 5 m ahead still is.
  EXPECT_TRUE(band.contains(0.09f, 5.0f));
  EXPECT_TRUE(band.contains(-0.15f, 5.0f));
  EXPECT_FALSE(band.contains(0.15f, 5.0f));
  // At a quarter of the resolution a pixel of disparity is four times the height error.
  g.f_px = 175;
  EXPECT_TRUE(LabelBand(c, 1.6, g).contains(0.10f, 1.5f));
}

TEST(GroundLabels, APreviousPixelAboveOrLeftOfTheImageCarriesNoLabel) {
  // Points moved out of the previous image (pixel_prev above it, left of it, below it) vote only
  // with their present height; the previous labels are never read outside the image.
  FrameContext ctx;
  ctx.geometry = geometry();
  GroundModel gm;
  gm.up = -Eigen::Vector3d::UnitY();
  gm.d = 1.6;
  gm.complete_frame();
  ctx.ground = gm;
  std::vector<fusion::SegmentationPoint> pts(3);
  for (auto& p : pts) {
    p.p_cam = Eigen::Vector3f(0, 1.6f - 0.5f, 3);  // 0.5 m up: not ground by its height
    p.pixel = {600, 600};
  }
  pts[0].pixel_prev = {100.0f, -40.0f};
  pts[1].pixel_prev = {-3.0f, 100.0f};
  pts[2].pixel_prev = {100.0f, 5000.0f};
  ctx.points = &pts;
  ctx.superpixels = cv::Mat(90, 160, CV_32SC1, cv::Scalar(0));
  ctx.superpixel_scale = 8;
  ctx.superpixel_count = 1;
  const cv::Mat previous(720, 1280, CV_16UC1, cv::Scalar(scene::kLabelGround));
  ctx.previous_labels = &previous;
  const auto sp = label_ground_points(ctx, GroundConfig{}, SceneVolume{});
  ASSERT_EQ(sp.size(), 1u);
  EXPECT_EQ(sp[0], 0) << "no point carried a ground label from outside the previous image";
  for (std::uint8_t g : ctx.is_ground) EXPECT_EQ(g, 0);
}

}  // namespace
}  // namespace sov::segmentation
