// Ground truth checked against itself: disparity against depth, warping cam1 onto cam0, object
// boxes against the geometry, the ground plane against the pose and the depth, free space.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "sim_test_util.h"
#include "sov/recording/recording.h"
#include "sov/scene/scene_frame.h"
#include "sov/sim/ground_truth.h"

namespace sov::sim {
namespace {

using Eigen::Vector3d;

/// Renders frame k of a setup as write_recording does (same pose, snapshot and noise key).
struct Frame {
  SceneSnapshot snap;
  Eigen::Isometry3d T_world_cam0;
  View left, right;
};

Frame render_frame(const SimSetup& su, std::uint64_t seed, int k, bool noise = true) {
  Frame f;
  const double ts = sim_time_s(frame_timestamp(k));
  f.T_world_cam0 = su.trajectory.at(ts).T_world_cam();
  f.snap = su.scene.at(ts);
  render_stereo(su.scene, f.snap, su.camera, f.T_world_cam0, 0, noise ? ((seed * 1000003ULL + k) | 1) : 0,
                &f.left, &f.right);
  return f;
}

TEST(SimGroundTruth, DisparityIsFocalTimesBaselineOverDepth) {
  test::TempDir dir("disp");
  const SimOptions o = test::small_options("street", 3, 4, dir.path() / "rec");
  ASSERT_TRUE(write_recording(o));
  auto rec = recording::RecordingReader::open(o.out);
  ASSERT_TRUE(rec) << rec.error().message;
  const double fb = rec->calibration().K0(0, 0) * rec->calibration().baseline_m();
  long checked = 0;
  for (std::size_t i = 0; i < rec->frame_count(); ++i) {
    auto depth = rec->load_gt_depth(i);
    auto disp = rec->load_gt_disparity(i);
    ASSERT_TRUE(depth && disp);
    for (int v = 0; v < depth->rows; ++v) {
      for (int u = 0; u < depth->cols; ++u) {
        const int mm = depth->at<std::uint16_t>(v, u), d256 = disp->at<std::uint16_t>(v, u);
        if (mm == 0) {
          EXPECT_EQ(d256, 0) << u << "," << v;  // sky: neither depth nor disparity
          continue;
        }
        const double z = mm / 1000.0;
        // Depth is rounded to 0.5 mm, which moves f*b/z by f*b*0.5e-3/z^2; disparity*256 is rounded.
        const double tol = fb * 0.5e-3 / (z * z) * 1.01 + 0.5 / 256 + 1e-9;
        ASSERT_NEAR(d256 / 256.0, fb / z, tol) << "pixel " << u << "," << v << " frame " << i;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 4L * 320 * 180 / 3);  // most of the image is ground and objects
}

TEST(SimGroundTruth, WarpingCam1ByDisparityReproducesCam0) {
  SimOptions o = test::small_options("street", 4, 1, "unused", 640, 360);
  auto su = make_setup(o);
  ASSERT_TRUE(su);
  for (int k : {0, 7}) {
    const Frame f = render_frame(*su, o.seed, k);
    const double fb = su->camera.f_px * su->camera.baseline_m;
    const int W = su->camera.width, H = su->camera.height;
    std::vector<double> err;
    for (int v = 1; v < H - 1; ++v) {
      for (int u = 1; u < W - 1; ++u) {
        const float z = f.left.depth.at<float>(v, u);
        if (z <= 0) continue;
        // Geometry edges are point-sampled (no anti-aliasing): skip pixels next to another surface.
        const int id = f.left.ids.at<int>(v, u);
        bool edge = false;
        for (int dv = -1; dv <= 1; ++dv) {
          for (int du = -1; du <= 1; ++du) edge = edge || f.left.ids.at<int>(v + dv, u + du) != id;
        }
        if (edge) continue;
        const double d = fb / z, x = u - d;  // pixel centre u + 0.5 lands on right pixel centre x + 0.5
        const int x0 = static_cast<int>(std::floor(x));
        if (x0 < 0 || x0 + 1 >= W) continue;
        // Left-right check with the right camera's true depth: both interpolated pixels must see
        // the same surface (else the point is occluded in cam1 or at an occlusion boundary).
        bool visible = true;
        for (int xr : {x0, x0 + 1}) {
          const float zr = f.right.depth.at<float>(v, xr);
          visible = visible && zr > 0 && std::abs(fb / zr - d) < 1.0 && f.right.ids.at<int>(v, xr) == id;
        }
        if (!visible) continue;
        const double a = x - x0;
        const double right =
            (1 - a) * f.right.grey.at<std::uint8_t>(v, x0) + a * f.right.grey.at<std::uint8_t>(v, x0 + 1);
        err.push_back(std::abs(right - f.left.grey.at<std::uint8_t>(v, u)));
      }
    }
    ASSERT_GT(err.size(), static_cast<std::size_t>(W * H / 2));
    std::sort(err.begin(), err.end());
    const double median = err[err.size() / 2], p95 = err[err.size() * 95 / 100];
    std::printf("frame %d: %zu pixels compared, median %.2f, p95 %.2f grey levels\n", k, err.size(), median,
                p95);
    // Lambertian shading and world-anchored texture make the two views agree exactly but for: the
    // sensor noise (sigma 0.8 grey in each image, ~1.0 in the difference), rounding to 8 bits
    // (sigma 0.3 each) and bilinear interpolation of the right image, whose error is largest at
    // the finest texture octave (faded in from 3 px wavelength). Expected: median ~0.8, p95 ~2.1
    // a wrong disparity (1 px) or view-dependent shading gives a median of several grey levels.
    EXPECT_LT(median, 1.5) << "frame " << k;
    EXPECT_LT(p95, 3.0) << "frame " << k;
  }
}

/// Projected bbox of world points into cam0; false if any is behind the camera.
bool project_bbox(const std::vector<Vector3d>& pts, const Eigen::Isometry3d& T_world_cam,
                  const CameraModel& cam, double b[4]) {
  b[0] = b[1] = 1e18, b[2] = b[3] = -1e18;
  for (const Vector3d& p : pts) {
    const Vector3d X = T_world_cam.inverse() * p;
    if (X.z() < 0.1) return false;
    const double u = cam.f_px * X.x() / X.z() + cam.cx, v = cam.f_px * X.y() / X.z() + cam.cy;
    b[0] = std::min(b[0], u), b[1] = std::min(b[1], v), b[2] = std::max(b[2], u), b[3] = std::max(b[3], v);
  }
  return true;
}

std::vector<Vector3d> box_corners(const Vector3d& lo, const Vector3d& hi, bool top_only) {
  std::vector<Vector3d> out;
  for (int c = 0; c < 8; ++c) {
    if (top_only && !(c & 4)) continue;
    out.emplace_back((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
  }
  return out;
}

TEST(SimGroundTruth, ObjectBoxesMatchPixelsAndGeometry) {
  int compared_with_geometry = 0;
  for (const char* name :
       {"boxes_and_poles", "holes_and_dropoffs", "cluttered", "head_height", "stairs_down", "street"}) {
    SimOptions o = test::small_options(name, 11, 1, "unused");
    auto su = make_setup(o);
    ASSERT_TRUE(su);
    const Frame f = render_frame(*su, o.seed, 0);
    const scene::SceneFrame sf =
        extract_scene_frame(su->scene, f.snap, su->camera, f.T_world_cam0, f.left, frame_timestamp(0), 0);
    ASSERT_FALSE(sf.objects.empty()) << name;
    for (const scene::SceneObject& so : sf.objects) {
      // Every pixel of the object's id lies in its bbox, and the bbox touches a pixel on each side.
      int count = 0, touch[4] = {0, 0, 0, 0};
      for (int v = 0; v < su->camera.height; ++v) {
        for (int u = 0; u < su->camera.width; ++u) {
          if (f.left.ids.at<int>(v, u) != so.id) continue;
          ++count;
          ASSERT_TRUE(u >= so.bbox[0] && u < so.bbox[2] && v >= so.bbox[1] && v < so.bbox[3])
              << name << " object " << so.id << " pixel " << u << "," << v;
          touch[0] += u == so.bbox[0], touch[1] += v == so.bbox[1], touch[2] += u + 1 == so.bbox[2],
              touch[3] += v + 1 == so.bbox[3];
        }
      }
      ASSERT_GT(count, 0);
      for (int s = 0; s < 4; ++s) EXPECT_GT(touch[s], 0) << name << " object " << so.id << " side " << s;
      // Unoccluded single-box objects and pits: the bbox is the projection of the geometry (a pit
      // is seen through its opening, the top face). Occlusion: rendering the object alone must
      // give the same pixel count.
      const SimObject& obj = su->scene.objects[so.id - 1];
      if (obj.parts.size() != 1 || obj.parts[0].kind == PrimitiveKind::kCylinder ||
          obj.parts[0].kind == PrimitiveKind::kSphere) {
        continue;
      }
      Scene alone = su->scene;
      alone.objects = {obj};
      alone.objects[0].id = so.id;
      const SceneSnapshot snap_alone = alone.at(f.snap.t_s);
      RenderOptions ro;
      const View v_alone = render_view(alone, snap_alone, su->camera, f.T_world_cam0, ro);
      if (cv::countNonZero(v_alone.ids == so.id) != count) continue;  // occluded by something
      double b[4];
      const Primitive& p = obj.parts[0];
      if (!project_bbox(box_corners(p.lo, p.hi, p.kind == PrimitiveKind::kPit), f.T_world_cam0, su->camera,
                        b))
        continue;
      if (b[0] < 0 || b[1] < 0 || b[2] > su->camera.width || b[3] > su->camera.height) continue;  // cut off
      // Pixels are sampled at their centres: the pixel bbox lies within 1 px of the projection.
      for (int s = 0; s < 4; ++s) EXPECT_NEAR(so.bbox[s], b[s], 1.0) << name << " object " << so.id;
      ++compared_with_geometry;
    }
  }
  // x86-64 compares 8 objects, aarch64 7 (its renderings differ slightly for the same seed: see
  // docs/aarch64.md); at least 5 keeps the check from passing on nothing.
  EXPECT_GE(compared_with_geometry, 5);
}

TEST(SimGroundTruth, GroundPlaneMatchesPoseAndGroundDepth) {
  test::TempDir dir("ground");
  const SimOptions o = test::small_options("street", 8, 3, dir.path() / "rec");
  ASSERT_TRUE(write_recording(o));
  auto rec = recording::RecordingReader::open(o.out);
  ASSERT_TRUE(rec);
  auto su = make_setup(o);
  ASSERT_TRUE(su);
  const CameraModel& cam = su->camera;
  ASSERT_EQ(rec->gt_objects().size(), rec->frame_count());
  for (std::size_t i = 0; i < rec->frame_count(); ++i) {
    auto sf = scene::parse_scene_frame(rec->gt_objects()[i]);
    ASSERT_TRUE(sf && sf->ground);
    const recording::PoseSample& pose = rec->gt_poses()[i];
    const Eigen::Quaterniond q(pose.q_wxyz[0], pose.q_wxyz[1], pose.q_wxyz[2], pose.q_wxyz[3]);
    // The world ground is z = 0 with up +z: in the camera, n = R^T e_z and d = camera height.
    const Vector3d n_expected = q.toRotationMatrix().transpose() * Vector3d::UnitZ();
    const Vector3d n(sf->ground->normal[0], sf->ground->normal[1], sf->ground->normal[2]);
    // The scene-frame JSON rounds the normal to 1e-6 and d to 1e-4 (0.1 mm).
    EXPECT_LT((n - n_expected).norm(), 1e-6);
    EXPECT_NEAR(sf->ground->d, pose.p[2], 0.5e-4 + 1e-9);
    EXPECT_NEAR(sf->ground->camera_height_m, pose.p[2], 0.5e-4 + 1e-9);
    EXPECT_GT(n.dot(Vector3d(0, -1, 0)), 0.9);  // up is -y in a roughly level camera
    // Every ground pixel's depth lies on the plane up to its 0.5 mm rounding along the ray, plus
    // the JSON rounding of d (0.05 mm) and of the normal (1e-6 * |X|).
    const Frame f = render_frame(*su, o.seed, static_cast<int>(i));
    auto depth = rec->load_gt_depth(i);
    ASSERT_TRUE(depth);
    long ground_pixels = 0;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        if (f.left.ids.at<int>(v, u) != kGroundId) continue;
        const Vector3d ray((u + 0.5 - cam.cx) / cam.f_px, (v + 0.5 - cam.cy) / cam.f_px, 1);
        const Vector3d X = depth->at<std::uint16_t>(v, u) / 1000.0 * ray;
        ASSERT_NEAR(n.dot(X) + sf->ground->d, 0,
                    0.5e-3 * std::abs(n.dot(ray)) + 0.5e-4 + 1e-6 * X.norm() + 1e-9)
            << u << "," << v;
        ++ground_pixels;
      }
    }
    EXPECT_GT(ground_pixels, cam.width * cam.height / 5);
  }
}

TEST(SimGroundTruth, FreeSpaceCorridorHoldsNoVisibleObstacle) {
  int with_free_space = 0, blocked_ahead = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    SimOptions o = test::small_options("cluttered", seed, 1, "unused");
    auto su = make_setup(o);
    ASSERT_TRUE(su);
    const Frame f = render_frame(*su, seed, 0, false);
    const auto fs = true_free_space(f.snap, f.T_world_cam0);
    if (!fs) continue;
    ++with_free_space;
    EXPECT_GE(fs->width_m, 0.9);
    EXPECT_LE(fs->depth_m, 5.0);
    EXPECT_LE(std::abs(fs->azimuth_deg), 40.0);
    if (fs->depth_m < 5.0 || fs->azimuth_deg != 0) ++blocked_ahead;
    // No visible point of an obstacle (0.05..2.2 m above ground, or below it) lies in the corridor.
    const Eigen::Isometry3d& T = f.T_world_cam0;
    const Eigen::Vector2d foot = T.translation().head<2>();
    const Eigen::Vector2d heading = T.linear().col(2).head<2>().normalized();
    const Eigen::Vector2d right(heading.y(), -heading.x());
    const double a = fs->azimuth_deg * M_PI / 180;
    const Eigen::Vector2d dir = std::cos(a) * heading + std::sin(a) * right, perp(dir.y(), -dir.x());
    const CameraModel& cam = su->camera;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        if (f.left.ids.at<int>(v, u) <= 0) continue;
        const float z = f.left.depth.at<float>(v, u);
        const Vector3d P =
            T * Vector3d(z * (u + 0.5 - cam.cx) / cam.f_px, z * (v + 0.5 - cam.cy) / cam.f_px, z);
        if (P.z() > 2.2 || (P.z() > -0.001 && P.z() < 0.05)) continue;
        const double fwd = (P.head<2>() - foot).dot(dir), lat = (P.head<2>() - foot).dot(perp);
        // 1 cm margin: the point lies on the obstacle's surface, the corridor ends where it starts.
        EXPECT_FALSE(fwd > 0 && fwd < fs->depth_m - 0.01 && std::abs(lat) < fs->width_m / 2 - 0.01)
            << "seed " << seed << " pixel " << u << "," << v << " fwd " << fwd << " lat " << lat;
      }
    }
  }
  EXPECT_EQ(with_free_space, 3);
  EXPECT_GE(blocked_ahead, 1);  // the row of boxes ahead forces a detour or a short corridor
}

}  // namespace
}  // namespace sov::sim
