// Negative obstacles on synthetic disparity maps: a camera 1.6 m above flat ground, pitched down,
// with pits (boxes cut into the ground, their floor and walls rendered) in front of it.
#include "negative_obstacles.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace sov::segmentation {
namespace {

constexpr double kHeight = 1.6, kPitchRad = 12.0 * 3.14159265358979 / 180.0;

/// A pit in the heading frame: forward f0..f1, lateral l0..l1 (m), depth (m).
struct Pit {
  double f0, f1, l0, l1, depth;
};

/// The camera's axes in the heading frame (forward, lateral = right, up) and the plane it sees.
struct Rig {
  Eigen::Vector3d x{0, 1, 0};
  Eigen::Vector3d y{-std::sin(kPitchRad), 0, -std::cos(kPitchRad)};
  Eigen::Vector3d z{std::cos(kPitchRad), 0, -std::sin(kPitchRad)};
  pipeline::RectifiedGeometry geometry{700, 640, 360, 0.15, {1280, 720}};

  GroundModel ground() const {
    GroundModel g;
    g.up = Eigen::Vector3d(x.z(), y.z(), z.z());  // the heading frame's up in camera axes
    g.d = kHeight;
    g.complete_frame();
    return g;
  }
  /// The disparity of the scene seen from `forward_m` along the heading: a height field (the
  /// ground, lowered inside the pits to the deepest pit holding the point) marched along each ray
  /// from where it crosses the ground, so pits inside pits are stairs.
  cv::Mat render(const std::vector<Pit>& pits, double forward_m) const {
    cv::Mat disp(geometry.size, CV_32FC1, cv::Scalar(0));
    const Eigen::Vector3d C(forward_m, 0, kHeight);
    auto floor_at = [&](const Eigen::Vector3d& P) {
      double h = 0;
      for (const Pit& p : pits) {
        if (P.x() >= p.f0 && P.x() <= p.f1 && P.y() >= p.l0 && P.y() <= p.l1) h = std::min(h, -p.depth);
      }
      return h;
    };
    for (int v = 0; v < disp.rows; ++v) {
      for (int u = 0; u < disp.cols; ++u) {
        const Eigen::Vector3d D =
            (u + 0.5 - geometry.cx) / geometry.f_px * x + (v + 0.5 - geometry.cy) / geometry.f_px * y + z;
        if (D.z() >= -1e-6) continue;  // sky
        double t = C.z() / -D.z();     // z along the optical axis, D having 1 along it
        auto above = [&](double s) { return (C + s * D).z() > floor_at(C + s * D); };
        if (floor_at(C + t * D) < 0) {
          constexpr double kDt = 0.04;  // then bisected to 1.25 mm
          while (t < 60 && above(t)) t += kDt;
          double lo = t - kDt;
          for (int k = 0; k < 5; ++k) {
            const double mid = (lo + t) / 2;
            (above(mid) ? lo : t) = mid;
          }
        }
        disp.at<float>(v, u) = static_cast<float>(geometry.f_px * geometry.baseline_m / t);
      }
    }
    return disp;
  }
  /// T_curr_prev of a step of `s` metres along the heading.
  Eigen::Isometry3d step(double s) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = -s * Eigen::Vector3d(x.x(), y.x(), z.x());
    return T;
  }
};

/// Runs the detector over frames walking `step_m` a frame; returns each frame's result.
/// Frames k with hidden[k] true render no pit (a frame of poor disparity over the hole).
std::vector<NegativeResult> run(const std::vector<Pit>& pits, int frames, double step_m,
                                const NegativeConfig& config = {}, const std::vector<bool>& hidden = {}) {
  const Rig rig;
  NegativeDetector detector(config, SceneVolume{});
  IdAllocator ids;
  std::vector<NegativeResult> out;
  for (int k = 0; k < frames; ++k) {
    const bool hide = k < static_cast<int>(hidden.size()) && hidden[k];
    const cv::Mat disp = rig.render(hide ? std::vector<Pit>{} : pits, k * step_m);
    FrameContext ctx;
    ctx.geometry = rig.geometry;
    ctx.disparity = &disp;
    ctx.ground = rig.ground();
    if (k > 0) ctx.T_curr_prev = rig.step(step_m), ctx.motion_confidence = 1;
    out.push_back(detector.process(ctx, ids));
  }
  return out;
}

/// Forward and lateral of a camera-frame point in the heading frame.
Eigen::Vector2d on_ground(const Eigen::Vector3f& X) {
  const GroundModel g = Rig().ground();
  return {g.forward.dot(X.cast<double>()), g.right.dot(X.cast<double>())};
}

TEST(NegativeObstacles, FlatGroundHasNone) {
  const Rig rig;
  const cv::Mat disp = rig.render({}, 0);
  EXPECT_TRUE(find_negative_candidates(disp, rig.geometry, rig.ground(), {}, {}).empty());
  for (const NegativeResult& r : run({}, 5, 0.1)) EXPECT_TRUE(r.objects.empty());
}

TEST(NegativeObstacles, DeepHoleIsConfirmedAfterThreeFramesWithItsNearEdge) {
  const Pit hole{3.0, 3.6, -0.3, 0.3, 0.5};
  const std::vector<NegativeResult> frames = run({hole}, 6, 0.0);
  EXPECT_TRUE(frames[0].objects.empty());
  EXPECT_TRUE(frames[1].objects.empty());
  ASSERT_EQ(frames[2].objects.size(), 1u);
  const scene::SceneObject& o = frames[2].objects[0];
  EXPECT_EQ(o.object_class, scene::ObjectClass::kNegative);
  EXPECT_GT(o.id, 0);
  // The nearest crossing is the hole's near edge: 3.0 m ahead on the ground, 1.6 m below.
  EXPECT_NEAR(o.distance_m, std::hypot(3.0, kHeight), 0.1);
  EXPECT_NEAR(o.azimuth_deg, 0.0, 2.0);
  EXPECT_NEAR(o.size[0], 0.6, 0.1);  // width across
  // Every crossing point lies over the opening (one grid cell of slack).
  ASSERT_FALSE(frames[2].blockers.empty());
  for (const Eigen::Vector3f& b : frames[2].blockers) {
    const Eigen::Vector2d fl = on_ground(b);
    EXPECT_GT(fl.x(), 3.0 - 0.1);
    EXPECT_LT(fl.x(), 3.6 + 0.1);
    EXPECT_LT(std::abs(fl.y()), 0.3 + 0.1);
  }
  // The image box holds the hole's projection and the label pixels carry the id.
  EXPECT_LT(o.bbox[0], 640);
  EXPECT_GT(o.bbox[2], 640);
  ASSERT_FALSE(frames[2].pixels.empty());
  for (const auto& [px, id] : frames[2].pixels) {
    EXPECT_EQ(id, o.id);
    EXPECT_GE(px.x, o.bbox[0]);
    EXPECT_LT(px.x, o.bbox[2]);
    EXPECT_GE(px.y, o.bbox[1]);
    EXPECT_LT(px.y, o.bbox[3]);
  }
  for (int k = 3; k < 6; ++k) {
    ASSERT_EQ(frames[k].objects.size(), 1u);
    EXPECT_EQ(frames[k].objects[0].id, o.id);
  }
}

TEST(NegativeObstacles, ShallowPitIsNone) {
  for (const NegativeResult& r : run({{3.0, 3.6, -0.3, 0.3, 0.12}}, 5, 0.1)) EXPECT_TRUE(r.objects.empty());
}

/// Paints into `disp` the front face (forward f, lateral l0..l1, up to `top`) of a box standing on
/// the ground, seen by `rig` from the foot point; returns its image columns [u0, u1).
std::pair<int, int> paint_box(cv::Mat& disp, const Rig& rig, double f, double l0, double l1, double top) {
  const pipeline::RectifiedGeometry& g = rig.geometry;
  int u0 = disp.cols, u1 = 0;
  for (int v = 0; v < disp.rows; ++v) {
    for (int u = 0; u < disp.cols; ++u) {
      const Eigen::Vector3d D = (u + 0.5 - g.cx) / g.f_px * rig.x + (v + 0.5 - g.cy) / g.f_px * rig.y + rig.z;
      if (!(D.x() > 0)) continue;
      const double t = f / D.x();  // the ray meets the face's plane; t is z along the optical axis
      const Eigen::Vector3d P = t * D + Eigen::Vector3d(0, 0, kHeight);
      if (P.y() < l0 || P.y() > l1 || P.z() < 0 || P.z() > top) continue;
      disp.at<float>(v, u) = static_cast<float>(g.f_px * g.baseline_m / t);
      u0 = std::min(u0, u), u1 = std::max(u1, u + 1);
    }
  }
  return {u0, u1};
}

/// Moves every third sampled pixel (pixel_step 4) of `disp` lying more than 0.1 m under the
/// plane along its line of sight to `depth_m` under it: the noisy tail of a pit floor's reading.
void read_every_third_at(cv::Mat& disp, const Rig& rig, double depth_m) {
  const pipeline::RectifiedGeometry& g = rig.geometry;
  const GroundModel ground = rig.ground();
  const double fb = g.f_px * g.baseline_m;
  for (int v = 0; v < disp.rows; v += 4) {
    for (int u = 0; u < disp.cols; u += 4) {
      float& d = disp.at<float>(v, u);
      if (!(d > 0) || (u / 4 + v / 4) % 3 != 0) continue;
      const Eigen::Vector3d ray((u + 0.5 - g.cx) / g.f_px, (v + 0.5 - g.cy) / g.f_px, 1);
      const double z = fb / d, h = ground.up.dot(ray * z) + ground.d;
      if (h < -0.1) d = static_cast<float>(fb / (-(ground.d + depth_m) / ground.up.dot(ray)));
    }
  }
}

TEST(NegativeObstacles, APitFloorJustShallowerThanBelowMWithANoisyTailIsNoHole) {
  // 0.185 m deep 2.2 m ahead: the rim hides the first 0.25 m of its floor, so the cells the
  // floor's lines of sight cross there see no ground. A third of its samples reading 0.23 m is
  // noise on a shallow pit; two thirds reading 0.23 m (one 0.185 m) a pit deeper than below_m.
  const Rig rig;
  const Pit pothole{2.2, 2.8, -0.4, 0.4, 0.185};
  cv::Mat shallow = rig.render({pothole}, 0);
  read_every_third_at(shallow, rig, 0.23);
  // At most possible (a tentative blocker), never deep.
  for (const NegativeCandidate& c : find_negative_candidates(shallow, rig.geometry, rig.ground(), {}, {}))
    EXPECT_FALSE(c.deep);
  cv::Mat deep = rig.render({{2.2, 2.8, -0.4, 0.4, 0.23}}, 0);
  read_every_third_at(deep, rig, 0.185);
  const std::vector<NegativeCandidate> c = find_negative_candidates(deep, rig.geometry, rig.ground(), {}, {});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].deep);
}

TEST(NegativeObstacles, DeepPixelsBesideAnObstacleAreNoHole) {
  // A box 3.5 m ahead; the 20 columns of ground right of it read 0.7 of their disparity (the
  // matching's spread across its edge), which puts them far under the plane. Beside the box they
  // are no hole; the same strip with the occluder margin off is one.
  const Rig rig;
  cv::Mat disp = rig.render({}, 0);
  const auto [u0, u1] = paint_box(disp, rig, 3.5, -0.3, 0.3, 0.8);
  ASSERT_LT(u0, u1);
  const pipeline::RectifiedGeometry& g = rig.geometry;
  for (int v = 0; v < disp.rows; ++v) {
    for (int u = u1; u < u1 + 20; ++u) {
      const Eigen::Vector3d D = (u + 0.5 - g.cx) / g.f_px * rig.x + (v + 0.5 - g.cy) / g.f_px * rig.y + rig.z;
      const double forward = D.z() < 0 ? kHeight / -D.z() * D.x() : 1e9;  // where the ray meets the ground
      if (forward > 3.6 && forward < 4.6) disp.at<float>(v, u) *= 0.7f;
    }
  }
  EXPECT_TRUE(find_negative_candidates(disp, rig.geometry, rig.ground(), {}, {}).empty());
  NegativeConfig no_margin;
  no_margin.occluder_margin_px = 0;
  EXPECT_FALSE(find_negative_candidates(disp, rig.geometry, rig.ground(), no_margin, {}).empty());
}

TEST(NegativeObstacles, PlatformEdgeAcrossThePathIsFoundAtItsEdge) {
  const std::vector<NegativeResult> frames = run({{3.5, 40, -20, 20, 1.1}}, 4, 0.1);
  EXPECT_TRUE(frames[1].objects.empty());
  ASSERT_EQ(frames[2].objects.size(), 1u);
  ASSERT_EQ(frames[3].objects.size(), 1u);
  const scene::SceneObject& o = frames[3].objects[0];
  EXPECT_EQ(frames[2].objects[0].id, o.id);
  // The edge is 3.5 - 3 * 0.1 m ahead of the last frame's foot point.
  double nearest_forward = 1e9;
  for (const Eigen::Vector3f& b : frames[3].blockers)
    nearest_forward = std::min(nearest_forward, on_ground(b).x());
  EXPECT_NEAR(nearest_forward, 3.2, 0.1);
  EXPECT_GT(o.size[0], 3.0);  // across the path
}

TEST(NegativeObstacles, StairsDownAreFoundAtTheirTopEdge) {
  // Steps of 0.17 m: the first alone is too shallow, the well below it is not.
  std::vector<Pit> stairs;
  for (int k = 0; k < 8; ++k) stairs.push_back({3.0 + 0.3 * k, 8.0, -1.2, 1.2, 0.17 * (k + 1)});
  const std::vector<NegativeResult> frames = run(stairs, 3, 0.0);
  ASSERT_EQ(frames[2].objects.size(), 1u);
  double nearest_forward = 1e9;
  for (const Eigen::Vector3f& b : frames[2].blockers)
    nearest_forward = std::min(nearest_forward, on_ground(b).x());
  EXPECT_GT(nearest_forward, 3.0 - 0.05);
  EXPECT_LT(nearest_forward, 3.0 + 0.35);  // at the latest the second step's edge
}

TEST(NegativeObstacles, HolePassedByWhileWalkingKeepsItsId) {
  const std::vector<NegativeResult> frames = run({{3.0, 3.6, -0.3, 0.3, 1.2}}, 8, 0.15);
  int id = 0;
  for (int k = 2; k < 8; ++k) {
    ASSERT_EQ(frames[k].objects.size(), 1u) << "frame " << k;
    if (id == 0) id = frames[k].objects[0].id;
    EXPECT_EQ(frames[k].objects[0].id, id) << "frame " << k;
  }
  // The distance shrinks with the walk: 3.0 - 7 * 0.15 m ahead in the last frame.
  EXPECT_NEAR(frames[7].objects[0].distance_m, std::hypot(3.0 - 7 * 0.15, kHeight), 0.12);
}

TEST(NegativeObstacles, HoleLeavingUnderTheImageStaysReportedWhileSeenAndBlocksOutOfView) {
  // The ground the image's bottom row sees: 1.96 m ahead.
  const double bottom_m = kHeight / std::tan(kPitchRad + std::atan(360.0 / 700.0));
  const Pit hole{3.0, 3.6, -0.3, 0.3, 1.2};
  constexpr double kStep = 0.15;
  constexpr int kFrames = 16;
  const std::vector<NegativeResult> frames = run({hole}, kFrames, kStep);
  int id = 0, out_of_view = 0;
  for (int k = 2; k < kFrames; ++k) {
    const double near = hole.f0 - k * kStep, far = hole.f1 - k * kStep;
    if (far > bottom_m + 0.1) {
      // Part of the opening is in the image: reported, with one id, its box on the bottom edge
      // once the near edge has gone under it.
      ASSERT_EQ(frames[k].objects.size(), 1u) << "frame " << k;
      if (id == 0) id = frames[k].objects[0].id;
      EXPECT_EQ(frames[k].objects[0].id, id) << "frame " << k;
      if (near < bottom_m - 0.1) {
        EXPECT_EQ(frames[k].objects[0].bbox[3], 720) << "frame " << k;
      }
    } else if (far < bottom_m - 0.1) {
      // Wholly under the image: no object, but the opening, moved by the walk, still blocks.
      ++out_of_view;
      EXPECT_TRUE(frames[k].objects.empty()) << "frame " << k;
      ASSERT_FALSE(frames[k].blockers.empty()) << "frame " << k;
      for (const Eigen::Vector3f& b : frames[k].blockers) {
        const Eigen::Vector2d fl = on_ground(b);
        EXPECT_GT(fl.x(), near - 0.15) << "frame " << k;
        EXPECT_LT(fl.x(), far + 0.15) << "frame " << k;
        EXPECT_LT(std::abs(fl.y()), 0.3 + 0.15) << "frame " << k;
      }
    }
  }
  EXPECT_GE(out_of_view, 3);
}

TEST(NegativeObstacles, UnconfirmedHoleIsATentativeBlockerOnly) {
  const std::vector<NegativeResult> frames = run({{3.0, 3.6, -0.3, 0.3, 0.8}}, 3, 0.0);
  for (int k = 0; k < 2; ++k) {
    EXPECT_TRUE(frames[k].objects.empty());
    EXPECT_TRUE(frames[k].blockers.empty());
    ASSERT_FALSE(frames[k].tentative_blockers.empty());
    for (const Eigen::Vector3f& b : frames[k].tentative_blockers) {
      const Eigen::Vector2d fl = on_ground(b);
      EXPECT_GT(fl.x(), 3.0 - 0.1);
      EXPECT_LT(fl.x(), 3.6 + 0.1);
    }
  }
  EXPECT_EQ(frames[2].objects.size(), 1u);
  EXPECT_FALSE(frames[2].blockers.empty());
  EXPECT_TRUE(frames[2].tentative_blockers.empty());
}

TEST(NegativeObstacles, AHoleSeenInEveryThirdFrameIsConfirmedOnItsThirdSighting) {
  // A far hole whose far wall only just reaches below_m under the plane flickers in and out of
  // the candidates; gaps of max_confirm_gap_frames (2) still confirm it, a longer one does not.
  const std::vector<bool> hidden{false, true, true, false, true, true, false};
  const std::vector<NegativeResult> frames = run({{3.0, 3.6, -0.3, 0.3, 0.8}}, 7, 0.0, {}, hidden);
  for (int k = 0; k < 6; ++k) EXPECT_TRUE(frames[k].objects.empty()) << "frame " << k;
  EXPECT_EQ(frames[6].objects.size(), 1u);
  const std::vector<bool> longer{false, true, true, true, false, true, true, true, false};
  for (const NegativeResult& r : run({{3.0, 3.6, -0.3, 0.3, 0.8}}, 9, 0.0, {}, longer))
    EXPECT_TRUE(r.objects.empty());
}

TEST(NegativeObstacles, WalkingOverAHoleIsUnderFootAndNotAfter) {
  // A hole 0.6 m long walked over at 0.15 m a frame: seen ahead, then under the image, under the
  // foot point from frame 20 (3.0 / 0.15) to 24 (3.6 / 0.15), behind after.
  const std::vector<NegativeResult> frames = run({{3.0, 3.6, -0.3, 0.3, 1.2}}, 30, 0.15);
  for (int k = 0; k < 30; ++k) {
    const double near = 3.0 - k * 0.15, far = 3.6 - k * 0.15;
    if (near < -0.05 && far > 0.05) {
      EXPECT_TRUE(frames[k].under_foot) << "frame " << k;
    }
    if (near > 0.3 || far < -0.3) {
      EXPECT_FALSE(frames[k].under_foot) << "frame " << k;
    }
  }
}

TEST(NegativeObstacles, CoversFootPoint) {
  const GroundModel g = Rig().ground();
  auto at = [&](double f, double l) { return (f * g.forward + l * g.right - g.d * g.up).cast<float>(); };
  const std::vector<Eigen::Vector3f> around{at(-0.3, -0.3), at(0.05, 0.0), at(0.3, 0.3)};
  EXPECT_TRUE(covers_foot_point(around, g, 0.2f));
  const std::vector<Eigen::Vector3f> ahead{at(0.5, -0.3), at(1.0, 0.3)};
  EXPECT_FALSE(covers_foot_point(ahead, g, 0.2f));
}

/// Runs a detector on a still camera over one set of pits a frame; the objects reported each frame.
std::vector<std::size_t> reported_counts(const std::vector<std::vector<Pit>>& frames) {
  const Rig rig;
  NegativeDetector detector({}, SceneVolume{});
  IdAllocator ids;
  std::vector<std::size_t> out;
  for (const std::vector<Pit>& pits : frames) {
    const cv::Mat disp = rig.render(pits, 0);
    FrameContext ctx;
    ctx.geometry = rig.geometry;
    ctx.disparity = &disp;
    ctx.ground = rig.ground();
    out.push_back(detector.process(ctx, ids).objects.size());
  }
  return out;
}

TEST(NegativeObstacles, OutliersThatDoNotComeBackAreNeverReported) {
  // A patch under the ground at a new place every frame, >= 0.6 m from those of the
  // max_confirm_gap_frames + 1 (3) frames before (stereo outliers).
  ASSERT_EQ(NegativeConfig{}.max_confirm_gap_frames, 2);
  const Rig rig;
  const Pit places[4] = {{2.0, 2.6, -1.4, -0.8, 0.8},
                         {2.0, 2.6, -0.2, 0.4, 0.8},
                         {2.0, 2.6, 1.0, 1.6, 0.8},
                         {3.4, 4.0, -0.8, -0.2, 0.8}};
  std::vector<std::vector<Pit>> frames;
  for (int k = 0; k < 8; ++k) {
    frames.push_back({places[k % 4]});
    const cv::Mat disp = rig.render(frames.back(), 0);
    EXPECT_EQ(find_negative_candidates(disp, rig.geometry, rig.ground(), {}, {}).size(), 1u) << "frame " << k;
  }
  EXPECT_EQ(reported_counts(frames), std::vector<std::size_t>(8, 0));
}

TEST(NegativeObstacles, HoleSeenInTwoFramesOnlyIsNeverReported) {
  const std::vector<Pit> hole{{3.0, 3.6, -0.3, 0.3, 0.8}};
  EXPECT_EQ(reported_counts({hole, {}, hole, {}, {}, {}}), std::vector<std::size_t>(6, 0));
}

TEST(NegativeObstacles, HoleMissingFromOneFrameIsStillConfirmed) {
  const std::vector<Pit> hole{{3.0, 3.6, -0.3, 0.3, 0.8}};
  // Seen in frames 0, 2 and 3: confirmed in frame 3.
  EXPECT_EQ(reported_counts({hole, {}, hole, hole, hole}), (std::vector<std::size_t>{0, 0, 0, 1, 1}));
}

TEST(NegativeObstacles, TheDepthTestFollowsWhatAHoleCanShowAtRange) {
  // From 1.6 m a hole 0.5 m long shows 0.2 m of its far wall 4 m away, 0.16 m 5 m away.
  const NegativeConfig c;
  EXPECT_NEAR(possible_from_m(c, 1.6f), 4.0f, 1e-5f);
  EXPECT_FLOAT_EQ(deep_below_m(c, 1.6f, 2.0f), c.below_m);
  EXPECT_FLOAT_EQ(deep_below_m(c, 1.6f, 4.0f), c.below_m);
  EXPECT_NEAR(deep_below_m(c, 1.6f, 5.0f), 0.16f, 1e-5f);
}

/// The one candidate of `pits` seen from the foot point, or nullopt.
std::optional<NegativeCandidate> only_candidate(const std::vector<Pit>& pits) {
  const Rig rig;
  std::vector<NegativeCandidate> c =
      find_negative_candidates(rig.render(pits, 0), rig.geometry, rig.ground(), {}, {});
  if (c.size() != 1) return std::nullopt;
  return std::move(c.front());
}

// A deep hole 4.4 m ahead: 0.4 m long its far wall shows 0.15 m down (0.4 * 1.6 / 4.4), 0.6 m long
// 0.22 m.
const Pit kFarShortHole{4.4, 4.8, -0.4, 0.4, 1.0}, kFarLongHole{4.4, 5.0, -0.4, 0.4, 1.0};

TEST(NegativeObstacles, AFarHoleThatShowsLessThanBelowMIsPossible) {
  const auto possible = only_candidate({kFarShortHole});
  ASSERT_TRUE(possible.has_value());
  EXPECT_FALSE(possible->deep);
  const auto deep = only_candidate({kFarLongHole});
  ASSERT_TRUE(deep.has_value());
  EXPECT_TRUE(deep->deep);
  // Nearer than possible_from_m the same shallow reading is a shallow pit: nothing.
  EXPECT_FALSE(only_candidate({{2.5, 3.1, -0.4, 0.4, 0.15}}).has_value());
}

TEST(NegativeObstacles, APossibleHoleIsATentativeBlockerButNoObject) {
  const std::vector<NegativeResult> frames = run({kFarShortHole}, 6, 0.0);
  for (const NegativeResult& r : frames) {
    EXPECT_TRUE(r.objects.empty());
    EXPECT_TRUE(r.blockers.empty());
    EXPECT_FALSE(r.tentative_blockers.empty());
  }
}

TEST(NegativeObstacles, AShallowPitWalkedTowardsFromRangeIsNeverReported) {
  // 0.15 m deep, 0.6 m long: possible while far, shallow once near; never deep.
  for (const NegativeResult& r : run({{4.6, 5.2, -0.4, 0.4, 0.15}}, 20, 0.15)) EXPECT_TRUE(r.objects.empty());
}

TEST(NegativeObstacles, FramesAHoleWasPossibleInConfirmItWhenItIsFirstSeenDeep) {
  ASSERT_EQ(NegativeConfig{}.confirm_run_frames, 6);
  const std::vector<Pit> possible{kFarShortHole}, deep{kFarLongHole};
  // Possible in five frames running, deep in the sixth: reported at once.
  EXPECT_EQ(reported_counts({possible, possible, possible, possible, possible, deep, deep}),
            (std::vector<std::size_t>{0, 0, 0, 0, 0, 1, 1}));
  // Deep twice, then possible in the third frame running (a hole passing under the image's
  // bottom edge leaves the top of its far wall): reported in the third.
  EXPECT_EQ(reported_counts({deep, deep, possible, possible}), (std::vector<std::size_t>{0, 0, 1, 1}));
  // A short run with one deep frame (stereo flicker beside an obstacle far ahead): not reported.
  EXPECT_EQ(reported_counts({possible, deep, possible, {}, {}, {}}), std::vector<std::size_t>(6, 0));
  // Possible sightings with gaps, deep once: a patch read too low now and then, never reported.
  EXPECT_EQ(reported_counts({possible, {}, deep, {}, possible, {}}), std::vector<std::size_t>(6, 0));
  // Seen possible only, however long: never reported.
  EXPECT_EQ(reported_counts(std::vector<std::vector<Pit>>(8, possible)), std::vector<std::size_t>(8, 0));
}

TEST(NegativeObstacles, DeepSightingsBeyondPossibleFromMConfirmOnlyInARun) {
  // Beyond possible_from_m (4 m from 1.6 m) a reading deeper than below_m is as likely stereo
  // flicker as a long hole: three deep sightings with gaps there (as beside clutter 4.2-4.9 m
  // ahead) are not reported, the same three frames running are, and nearer than possible_from_m
  // gaps still confirm (AHoleSeenInEveryThirdFrameIsConfirmedOnItsThirdSighting).
  const Pit far{4.4, 5.0, -0.4, 0.4, 1.0};
  const auto c = only_candidate({far});
  ASSERT_TRUE(c.has_value());
  ASSERT_TRUE(c->deep_below);
  const auto h = static_cast<float>(kHeight);
  ASSERT_GT(std::sqrt(c->nearest_m * c->nearest_m - h * h), possible_from_m({}, h));
  const std::vector<Pit> hole{far};
  EXPECT_EQ(reported_counts({hole, {}, hole, {}, hole, {}}), std::vector<std::size_t>(6, 0));
  EXPECT_EQ(reported_counts({hole, hole, hole}), (std::vector<std::size_t>{0, 0, 1}));
}

TEST(NegativeObstacles, AHoleWalkedTowardsFromRangeIsReportedWhenFirstSeenDeep) {
  // 0.5 m long: its far wall shows below_m from 4 m (0.5 * 1.6 / 0.2), its depth test passes from
  // about 4.1 m (deep_below_m at its near rim, the stereo of the synthetic scene exact). Walked
  // towards from 5 m at 0.1 m a frame it has been possible for frames by then: reported in the
  // first frame it is deep.
  const Pit hole{5.0, 5.5, -0.4, 0.4, 1.0};
  const std::vector<NegativeResult> frames = run({hole}, 16, 0.1);
  const Rig rig;
  int first_deep = -1, first_reported = -1;
  for (int k = 0; k < 16; ++k) {
    const GroundModel g = rig.ground();
    if (first_reported < 0 && !frames[k].objects.empty()) first_reported = k;
    if (first_deep < 0) {
      const auto c = find_negative_candidates(rig.render({hole}, k * 0.1), rig.geometry, g, {}, {});
      if (std::any_of(c.begin(), c.end(), [](const NegativeCandidate& x) { return x.deep; })) first_deep = k;
    }
  }
  ASSERT_GE(first_deep, NegativeConfig{}.confirm_run_frames - 1);  // possible in the frames before
  EXPECT_EQ(first_reported, first_deep);
}

TEST(NegativeObstacles, TwoHolesApartAreTwoObjects) {
  const std::vector<NegativeResult> frames =
      run({{2.5, 3.0, -1.6, -1.0, 0.6}, {3.0, 3.5, 0.8, 1.4, 0.6}}, 3, 0.0);
  ASSERT_EQ(frames[2].objects.size(), 2u);
  EXPECT_NE(frames[2].objects[0].id, frames[2].objects[1].id);
  const double a0 = frames[2].objects[0].azimuth_deg, a1 = frames[2].objects[1].azimuth_deg;
  EXPECT_LT(std::min(a0, a1), -10);
  EXPECT_GT(std::max(a0, a1), 10);
}

}  // namespace
}  // namespace sov::segmentation
