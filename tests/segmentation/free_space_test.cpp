// The best free direction on synthetic point sets: boxes and holes placed on the ground in the
// heading frame, seen by a camera 1.6 m up with a chosen pitch and roll.
#include "free_space.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace sov::segmentation {
namespace {

constexpr double kHeight = 1.6, kDeg = 3.14159265358979 / 180.0, kF = 700;

/// A camera at the foot point's height, pitched down and rolled, and the points it sees, built in
/// the heading frame (forward, lateral = right, up).
class Scene {
 public:
  explicit Scene(double pitch_deg = 12, double roll_deg = 0) {
    const double p = pitch_deg * kDeg, r = roll_deg * kDeg;
    const Eigen::Vector3d x0(0, 1, 0), y0(-std::sin(p), 0, -std::cos(p)), z(std::cos(p), 0, -std::sin(p));
    x_ = std::cos(r) * x0 + std::sin(r) * y0;  // roll about the optical axis
    y_ = -std::sin(r) * x0 + std::cos(r) * y0;
    z_ = z;
    ground_.up = Eigen::Vector3d(x_.z(), y_.z(), z_.z());
    ground_.d = kHeight;
    ground_.complete_frame();
  }
  /// The front face of a box at forward f, lateral l0..l1, up to top, one point a model pixel
  /// (2 input pixels) apart as the fused set holds them.
  void box(double f, double l0, double l1, double top, bool ground = false) {
    const double spacing = f * 2 / kF;
    for (double l = l0; l <= l1; l += spacing) {
      for (double u = 0.02; u <= top; u += spacing) add(f, l, u, ground);
    }
  }
  void add(double f, double l, double u, bool ground = false) {
    fusion::SegmentationPoint p;
    p.p_cam = to_camera(f, l, u);
    p.confidence = confidence_;
    points_.push_back(p);
    ground_flag_.push_back(ground ? 1 : 0);
  }
  /// Forgets the points (the next frame's are added anew).
  void clear() { points_.clear(), ground_flag_.clear(); }
  /// Moves the camera `s` metres along the heading: the points added from now on are seen from
  /// there, and the next free_space() passes the step as the frame's motion.
  void walk(double s) {
    walked_ += s;
    step_ = s;
  }
  std::optional<scene::FreeSpace> free_space(const NegativeResult& negatives = {},
                                             const FreeSpaceConfig& config = {},
                                             BlockerMemory* memory = nullptr) {
    return find_free_space(context(), negatives, config, SceneVolume{}, memory);
  }
  /// The frame's context (its points, their heights, the step walked since the last one).
  FrameContext context() {
    FrameContext ctx;
    ctx.geometry = {kF, 640, 360, 0.15, {1280, 720}};
    ctx.points = &points_;
    ctx.ground = ground_;
    for (const auto& p : points_) ctx.height.push_back(ground_.height(p.p_cam));
    ctx.is_ground = ground_flag_;
    ctx.motion_confidence = 1;
    // X_curr = X_prev - step along the heading, in camera axes.
    ctx.T_curr_prev.translation() = -step_ * Eigen::Vector3d(x_.x(), y_.x(), z_.x());
    step_ = 0;
    return ctx;
  }
  Eigen::Vector3f to_camera(double f, double l, double u) const {
    const Eigen::Vector3d W(f - walked_, l, u - kHeight);
    return Eigen::Vector3f(static_cast<float>(W.dot(x_)), static_cast<float>(W.dot(y_)),
                           static_cast<float>(W.dot(z_)));
  }

 private:
  Eigen::Vector3d x_, y_, z_;
  GroundModel ground_;
  std::vector<fusion::SegmentationPoint> points_;
  std::vector<std::uint8_t> ground_flag_;
  double walked_ = 0, step_ = 0;

 public:
  float confidence_ = 5;  ///< of the points added (frames tracked by the fusion)
};

TEST(FreeSpace, NothingAroundIsStraightAheadFullDepthAndWidth) {
  Scene s;
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->azimuth_deg, 0);
  EXPECT_EQ(fs->depth_m, 5.0);
  EXPECT_NEAR(fs->width_m, 5.0, 1e-6);
}

TEST(FreeSpace, BoxOnThePathTurnsTheCorridorJustPastIt) {
  Scene s;
  s.box(2.0, -0.3, 0.3, 1.0);
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->depth_m, 5.0);
  // The box's corner (2 m ahead, 0.3 m aside) must be half a corridor and the clearance off its
  // axis: 2 sin(a) - 0.3 cos(a) >= 0.45 + 0.10 from a = 25 deg (22 deg without the clearance).
  // The box is symmetric: left wins the tie.
  EXPECT_LT(fs->azimuth_deg, 0);
  EXPECT_NEAR(std::abs(fs->azimuth_deg), 25, 0.01);
  EXPECT_GE(fs->width_m, FreeSpaceConfig{}.min_width_m);
  FreeSpaceConfig no_clearance;
  no_clearance.clearance_m = 0;
  const auto grazing = s.free_space({}, no_clearance);
  ASSERT_TRUE(grazing);
  EXPECT_NEAR(std::abs(grazing->azimuth_deg), 22, 0.01);
}

TEST(FreeSpace, AGapOnlyJustWideEnoughIsTakenWithoutTheClearance) {
  // Two boxes 2 m ahead with a 0.95 m gap centred on the path: the 0.9 m corridor passes, one
  // with the clearance on both sides (1.0 m) does not; the gap is still the way.
  Scene s;
  s.box(2.0, -2.0, -0.475, 1.0);
  s.box(2.0, 0.475, 2.0, 1.0);
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->azimuth_deg, 0);
  EXPECT_EQ(fs->depth_m, 5.0);
}

TEST(FreeSpace, GroundPointsDoNotBlock) {
  Scene s;
  s.box(2.0, -0.3, 0.3, 1.0, /*ground=*/true);
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->azimuth_deg, 0);
  EXPECT_EQ(fs->depth_m, 5.0);
}

TEST(FreeSpace, AThinBranchAcrossThePathBlocks) {
  // Not ground, 1.3-1.4 m up across the path 3 m ahead: whether or not the obstacle step made
  // an object of it, the wearer walks into it.
  Scene s;
  const double spacing = 3.0 * 2 / kF;
  for (double l = -0.6; l <= 0.6; l += spacing) {
    for (double u = 1.3; u <= 1.4; u += spacing) s.add(3.0, l, u);
  }
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_NE(fs->azimuth_deg, 0);
  EXPECT_EQ(fs->depth_m, 5.0);
}

TEST(FreeSpace, ABoxThatLeftTheViewStillBlocksWhileAhead) {
  // A box on the path 2.4 m ahead, then 1.2 m nearer: below the image's bottom edge (the camera
  // 1.6 m up, pitched 12 deg, sees the ground from about 2 m), so no point of it is seen.
  Scene s;
  BlockerMemory memory;
  s.box(2.4, -0.3, 0.3, 0.6);
  const auto seen = s.free_space({}, {}, &memory);
  ASSERT_TRUE(seen);
  EXPECT_NE(seen->azimuth_deg, 0);
  s.clear();
  s.walk(1.2);
  const auto remembered = s.free_space({}, {}, &memory);
  ASSERT_TRUE(remembered);
  EXPECT_NE(remembered->azimuth_deg, 0);
  // Without the memory the corridor runs straight through it.
  Scene fresh;
  fresh.walk(1.2);
  const auto forgotten = fresh.free_space();
  ASSERT_TRUE(forgotten);
  EXPECT_EQ(forgotten->azimuth_deg, 0);
  // Passed by: more than keep_behind_m behind the foot point it is forgotten.
  s.walk(1.2 + FreeSpaceConfig{}.keep_behind_m + 0.1);
  const auto passed = s.free_space({}, {}, &memory);
  ASSERT_TRUE(passed);
  EXPECT_EQ(passed->azimuth_deg, 0);
}

TEST(FreeSpace, PointsOfOneFrameOnlyAreNotRemembered) {
  // The cold start's points (one frame's disparity, confidence 1) block while seen but are not
  // carried out of view: a mismatch there is not confirmed by any other frame.
  Scene s;
  BlockerMemory memory;
  s.confidence_ = 1;
  s.box(2.4, -0.3, 0.3, 0.6);
  const auto seen = s.free_space({}, {}, &memory);
  ASSERT_TRUE(seen);
  EXPECT_NE(seen->azimuth_deg, 0);
  s.clear();
  s.walk(1.2);
  const auto after = s.free_space({}, {}, &memory);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->azimuth_deg, 0);
}

TEST(FreeSpace, ABoxStillInViewButNoLongerSeenIsForgotten) {
  // The memory holds what the image cannot show: a remembered point that projects into the
  // image and is not among this frame's points is gone (it moved, or it was noise).
  Scene s;
  BlockerMemory memory;
  s.box(3.5, -0.3, 0.3, 1.0);
  ASSERT_TRUE(s.free_space({}, {}, &memory));
  s.clear();
  s.walk(0.1);
  const auto fs = s.free_space({}, {}, &memory);
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->azimuth_deg, 0);
  EXPECT_EQ(fs->depth_m, 5.0);
}

TEST(FreeSpace, LowPartsBelowTheBlockerHeightDoNotBlock) {
  Scene s;
  s.box(2.0, -0.3, 0.3, 0.10);  // lower than min_blocker_height_m
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->azimuth_deg, 0);
}

TEST(FreeSpace, SparseOutliersDoNotBlockADensePatchDoes) {
  Scene sparse;
  for (int k = 0; k < 3; ++k) sparse.add(3.0, -0.05 * k, 1.0, 1);
  const auto a = sparse.free_space();
  ASSERT_TRUE(a);
  EXPECT_EQ(a->azimuth_deg, 0);
  EXPECT_EQ(a->depth_m, 5.0);

  Scene patch;  // a 10 cm pole, 1.5 m tall
  patch.box(3.0, -0.05, 0.05, 1.5);
  const auto b = patch.free_space();
  ASSERT_TRUE(b);
  EXPECT_NE(b->azimuth_deg, 0);
}

TEST(PolarBlockers, ACallsCellsDoNotCarryIntoTheNext) {
  // The map is kept from call to call: a call must see it empty whatever the one before held.
  const GroundModel level;  // camera frame = heading frame: forward z, right x
  auto patch = [](float x0, float z) {
    std::vector<Eigen::Vector3f> pts;
    for (float x = x0; x < x0 + 0.3f; x += 0.01f)
      for (float y = -0.5f; y < 0.5f; y += 0.01f) pts.emplace_back(x, y, z);
    return pts;
  };
  const std::vector<Eigen::Vector3f> a = patch(-0.15f, 3.0f), b = patch(0.9f, 2.0f);
  const std::vector<float> wa(a.size(), 0.001f), wb(b.size(), 0.001f);
  const FreeSpaceConfig config;
  const SceneVolume voi;
  const std::vector<PolarBlocker> first = polar_blockers(a, wa, {}, level, config, voi);
  const std::vector<PolarBlocker> other = polar_blockers(b, wb, {}, level, config, voi);
  const std::vector<PolarBlocker> again = polar_blockers(a, wa, {}, level, config, voi);
  EXPECT_TRUE(polar_blockers({}, {}, {}, level, config, voi).empty());
  ASSERT_FALSE(first.empty());
  ASSERT_FALSE(other.empty());
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].forward, again[k].forward) << k;
    EXPECT_EQ(first[k].lateral, again[k].lateral) << k;
  }
  for (const PolarBlocker& p : first) EXPECT_NEAR(p.forward, 3.0f, 0.01f);  // none of b's (2 m ahead)
}

TEST(FreeSpace, AConfirmedHoleBlocks) {
  Scene s;
  NegativeResult neg;
  for (double f = 2.5; f <= 3.1; f += 0.05) {
    for (double l = -0.3; l <= 0.3; l += 0.05) neg.blockers.push_back(s.to_camera(f, l, 0));
  }
  const auto fs = s.free_space(neg);
  ASSERT_TRUE(fs);
  EXPECT_NE(fs->azimuth_deg, 0);
  EXPECT_EQ(fs->depth_m, 5.0);
}

/// Crossing points over a hole from forward f0..f1, lateral l0..l1, 5 cm apart.
NegativeResult hole_at(const Scene& s, double f0, double f1, double l0, double l1) {
  NegativeResult neg;
  for (double f = f0; f <= f1 + 1e-9; f += 0.05) {
    for (double l = l0; l <= l1 + 1e-9; l += 0.05) neg.blockers.push_back(s.to_camera(f, l, 0));
  }
  return neg;
}

TEST(FreeSpace, ACorridorKeepsTheMarginClearOfAHole) {
  Scene s;
  const NegativeResult neg = hole_at(s, 2.0, 2.6, -0.3, 0.3);
  const FreeSpaceConfig config;
  const auto fs = s.free_space(neg, config);
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->depth_m, 5.0);
  // The hole's near corner (2 m ahead, 0.3 m aside) is half a corridor and the margin off its
  // axis: 2 sin(a) - 0.3 cos(a) >= 0.45 + 0.10 from a = 25 deg (22 deg without the margin).
  const double half = config.min_width_m / 2 + config.negative_margin_m;
  const double a = std::abs(fs->azimuth_deg) * kDeg;
  EXPECT_GE(2.0 * std::sin(a) - 0.3 * std::cos(a), half - 0.02);
  EXPECT_NEAR(std::abs(fs->azimuth_deg), 25, 1.01);
}

TEST(FreeSpace, AHoleJustBehindBlocksACorridorTurnedOverIt) {
  // The walker has just stepped past a hole beside the path: behind and to the right, within
  // the margin of the foot point; a corridor turned right starts over it.
  Scene s;
  const NegativeResult neg = hole_at(s, -0.6, -0.05, 0.1, 0.6);
  const auto turned = s.free_space(neg);
  ASSERT_TRUE(turned);
  EXPECT_EQ(turned->depth_m, 5.0);
  EXPECT_LT(turned->azimuth_deg, 0);  // away from the hole
  FreeSpaceConfig no_margin;
  no_margin.negative_margin_m = 0;
  const auto straight = s.free_space(neg, no_margin);
  ASSERT_TRUE(straight);
  EXPECT_EQ(straight->azimuth_deg, 0);
}

TEST(FreeSpace, ATentativeHoleBlocksToo) {
  Scene s;
  NegativeResult neg;
  neg.tentative_blockers = hole_at(s, 2.0, 2.6, -0.3, 0.3).blockers;
  const auto fs = s.free_space(neg);
  ASSERT_TRUE(fs);
  EXPECT_NEAR(std::abs(fs->azimuth_deg), 25, 1.01);
}

TEST(FreeSpace, StandingOverAHoleHasNoFreeDirection) {
  Scene s;
  NegativeResult neg = hole_at(s, -0.3, 0.4, -0.4, 0.4);
  neg.under_foot = true;
  EXPECT_FALSE(s.free_space(neg));
}

TEST(FreeSpace, TheBlockersBeforeTheNegativesThenTheRestIsTheOneCall) {
  // segmentation_stage.cpp finds the blockers (and updates the memory) before the negatives are
  // known: the same answer frame by frame, with a box seen then remembered, a hole, and standing
  // over the hole at the end.
  Scene s;
  BlockerMemory one_memory, split_memory;
  NegativeResult neg = hole_at(s, 3.0, 3.4, 0.2, 0.6);
  for (int frame = 0; frame < 4; ++frame) {
    s.clear();
    if (frame == 0) s.box(2.4, -0.3, 0.3, 0.6);  // then below the view: remembered
    neg.under_foot = frame == 3;
    const FrameContext ctx = s.context();
    const auto one = find_free_space(ctx, neg, {}, SceneVolume{}, &one_memory);
    const FreeSpaceBlockers blockers = free_space_blockers(ctx, {}, SceneVolume{}, &split_memory);
    const auto split = find_free_space(blockers, neg, {}, SceneVolume{});
    ASSERT_EQ(one.has_value(), frame < 3) << "frame " << frame;
    ASSERT_EQ(split.has_value(), one.has_value()) << "frame " << frame;
    if (frame == 1) {
      EXPECT_NE(one->azimuth_deg, 0);  // the remembered box turns it
    }
    if (one) {
      EXPECT_EQ(split->azimuth_deg, one->azimuth_deg) << "frame " << frame;
      EXPECT_EQ(split->depth_m, one->depth_m) << "frame " << frame;
      EXPECT_EQ(split->width_m, one->width_m) << "frame " << frame;
    }
    s.walk(0.6);
  }
}

TEST(FreeSpace, ObstacleJustShortOfFullDepthIsWithinTheTolerance) {
  Scene s;
  s.box(4.9, -0.5, 0.5, 1.0);
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->azimuth_deg, 0);  // 4.9 m ahead is within 0.25 m of the deepest (5 m)
  EXPECT_NEAR(fs->depth_m, 4.9, 0.02);
}

TEST(FreeSpace, HeadRollAndPitchDoNotMoveTheAnswer) {
  Scene level(12, 0), tilted(20, 8);
  for (Scene* s : {&level, &tilted}) {
    s->box(2.0, -1.2, -0.2, 1.0);
    s->box(3.0, 0.4, 1.0, 1.5);
  }
  const auto a = level.free_space(), b = tilted.free_space();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->azimuth_deg, b->azimuth_deg);
  EXPECT_NEAR(a->depth_m, b->depth_m, 0.05);
  EXPECT_NEAR(a->width_m, b->width_m, 0.051);
}

TEST(FreeSpace, WidthIsTheWidestCorridorFreeToTheDepth) {
  Scene s;
  s.box(2.0, -2.0, -0.8, 1.0);  // a gap of 1.6 m between two boxes, centred on the path
  s.box(2.0, 0.8, 2.0, 1.0);
  const auto fs = s.free_space();
  ASSERT_TRUE(fs);
  EXPECT_EQ(fs->azimuth_deg, 0);
  EXPECT_EQ(fs->depth_m, 5.0);
  EXPECT_NEAR(fs->width_m, 1.6, 0.051);
}

}  // namespace
}  // namespace sov::segmentation
