#pragma once
// Test-only: a synthetic segmentation set (FrameContext) of boxes standing on or hanging above a
// level ground, seen by a 1280x720 rectified camera (f 700 px, baseline 0.15 m) 1.6 m above it.

#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "context.h"
#include "ground_labels.h"
#include "sov/scene/labels.h"

namespace sov::segmentation::testing {

/// A box facing the camera: lateral x0..x1 (camera x, m), height above the ground h0..h1 (m),
/// front face at depth z (m).
struct FrontBox {
  float x0, x1, h0, h1, z;
  bool dynamic = false;
};

class SyntheticScene {
 public:
  static constexpr double kCameraHeightM = 1.6;

  SyntheticScene() {
    geometry_.size = {1280, 720};
    geometry_.f_px = 700;
    geometry_.cx = 640;
    geometry_.cy = 360;
    geometry_.baseline_m = 0.15;
    GroundModel g;
    g.d = kCameraHeightM;
    g.complete_frame();
    ground_ = g;
  }

  /// The front face's points, one a 2x2 block of pixels (as the fused model holds them); with
  /// keep_every > 1 only every keep_every-th of them (a sparse halo).
  void add(const FrontBox& b, int keep_every = 1) {
    int seen = 0;
    const double f = geometry_.f_px;
    for (int v = 1; v < geometry_.size.height; v += 2) {
      const double y = (v - geometry_.cy) / f * b.z;
      const double h = kCameraHeightM - y;
      if (h < b.h0 || h > b.h1) continue;
      for (int u = 1; u < geometry_.size.width; u += 2) {
        const double x = (u - geometry_.cx) / f * b.z;
        if (x < b.x0 || x > b.x1 || seen++ % keep_every != 0) continue;
        fusion::SegmentationPoint p;
        p.p_cam = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), b.z);
        p.pixel = {u, v};
        p.confidence = 5;
        p.dynamic = b.dynamic;
        points_.push_back(p);
      }
    }
  }

  /// A wall along the walk (the plane x = const, depth z0..z1, height h0..h1): one point a 2x2
  /// block where the pixel's ray meets it.
  void add_side_wall(float x, float z0, float z1, float h0, float h1) {
    const double f = geometry_.f_px;
    for (int u = 1; u < geometry_.size.width; u += 2) {
      const double rx = (u - geometry_.cx) / f;
      if (rx * x <= 0) continue;
      const double z = x / rx;
      if (z < z0 || z > z1) continue;
      for (int v = 1; v < geometry_.size.height; v += 2) {
        const double y = (v - geometry_.cy) / f * z;
        const double h = kCameraHeightM - y;
        if (h < h0 || h > h1) continue;
        fusion::SegmentationPoint p;
        p.p_cam = Eigen::Vector3f(x, static_cast<float>(y), static_cast<float>(z));
        p.pixel = {u, v};
        p.confidence = 5;
        points_.push_back(p);
      }
    }
  }

  /// Keeps the nearest point of each pixel (what the camera sees) and draws the disparity map of
  /// the visible points, each on its 2x2 block.
  void occlude() {
    std::map<std::pair<int, int>, fusion::SegmentationPoint> nearest;
    for (const auto& p : points_) {
      auto [it, inserted] = nearest.try_emplace({p.pixel.y, p.pixel.x}, p);
      if (!inserted && p.p_cam.z() < it->second.p_cam.z()) it->second = p;
    }
    points_.clear();
    disparity_ = cv::Mat::zeros(geometry_.size, CV_32F);
    for (const auto& [px, p] : nearest) {
      points_.push_back(p);
      const float d = static_cast<float>(geometry_.f_px * geometry_.baseline_m / p.p_cam.z());
      disparity_(cv::Rect(p.pixel.x - 1, p.pixel.y - 1, 2, 2)).setTo(d);
    }
  }

  /// Every point's pixel_prev: where it was before the camera moved by T_curr_prev.
  void set_previous_pixels(const Eigen::Isometry3d& T_curr_prev) {
    const Eigen::Isometry3f T_prev_curr = T_curr_prev.inverse().cast<float>();
    for (auto& p : points_) {
      if (p.dynamic) continue;
      const Eigen::Vector3f X = T_prev_curr * p.p_cam;
      p.pixel_prev = {static_cast<float>(geometry_.f_px * X.x() / X.z() + geometry_.cx),
                      static_cast<float>(geometry_.f_px * X.y() / X.z() + geometry_.cy)};
    }
  }

  /// The context as the ground step leaves it: heights, ground and VOI flags.
  FrameContext context(const SceneVolume& voi = {}) {
    FrameContext ctx;
    ctx.geometry = geometry_;
    ctx.points = &points_;
    ctx.ground = ground_;
    if (!disparity_.empty()) ctx.disparity = &disparity_;
    const scene::VoiMembership in_volume = ground_.volume(voi);
    for (const auto& p : points_) {
      const float h = ground_.height(p.p_cam);
      ctx.height.push_back(h);
      ctx.is_ground.push_back(std::abs(h) < 0.15f ? 1 : 0);
      ctx.in_voi.push_back(in_volume.contains(p.p_cam.x(), p.p_cam.y(), p.p_cam.z()) ? 1 : 0);
    }
    return ctx;
  }

  /// The label image the stage would paint from per-point object ids.
  cv::Mat labels(const std::vector<int>& point_object) const {
    cv::Mat out = cv::Mat::zeros(geometry_.size, CV_16UC1);
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if (point_object[i] > 0)
        paint_point(out, points_[i].pixel, 2, static_cast<std::uint16_t>(point_object[i]));
    }
    return out;
  }

  std::vector<fusion::SegmentationPoint>& points() { return points_; }

 private:
  pipeline::RectifiedGeometry geometry_;
  GroundModel ground_;
  std::vector<fusion::SegmentationPoint> points_;
  cv::Mat disparity_;  ///< CV_32F, after occlude()
};

}  // namespace sov::segmentation::testing
