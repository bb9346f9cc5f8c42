// The global model: motion compensation, the fusion map, merging and the soft reset.

#include "sov/fusion/global_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include <opencv2/imgproc.hpp>

namespace sov::fusion {

namespace {

bool motion_trusted(const pipeline::MotionEstimate* m, double min_confidence) {
  return m != nullptr && m->source != pipeline::MotionSource::kNone && m->confidence >= min_confidence;
}

/// Bilinear grey level of img at (x, y); negative outside the image.
float sample_bilinear(const cv::Mat& img, float x, float y) {
  if (!(x >= 0) || !(y >= 0) || x > static_cast<float>(img.cols - 1) ||
      y > static_cast<float>(img.rows - 1)) {
    return -1;
  }
  const int x0 = std::min(static_cast<int>(x), std::max(0, img.cols - 2));
  const int y0 = std::min(static_cast<int>(y), std::max(0, img.rows - 2));
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  const std::uint8_t* r0 = img.ptr<std::uint8_t>(y0);
  const std::uint8_t* r1 = img.ptr<std::uint8_t>(y1);
  return (r0[x0] * (1 - ax) + r0[x1] * ax) * (1 - ay) + (r1[x0] * (1 - ax) + r1[x1] * ax) * ay;
}

/// A point created from a measurement of this frame.
ModelPoint new_point(const Eigen::Vector3f& m, float grey, std::uint8_t dynamic) {
  ModelPoint p;
  p.p_cam = m;
  p.z_created = m.z();
  p.grey = grey;
  p.confidence = 1;
  p.dynamic = dynamic;
  p.measured = 1;
  p.on_map = 1;
  p.fresh = 1;
  return p;
}

constexpr float kMaxSplatHalfPx = 1.25f;  ///< at most 3x3 pixels a point in the fused depth

std::uint16_t saturating_inc(std::uint16_t v) {
  return v == std::numeric_limits<std::uint16_t>::max() ? v : static_cast<std::uint16_t>(v + 1);
}

}  // namespace

cv::Mat reuse_output(cv::Mat& keep, cv::Size size, int type) {
  // Reused only when nobody else holds it (the consumer dropped last frame's): a fresh image of
  // megabytes a frame costs page faults, and the caller overwrites every pixel anyway.
  const bool free = keep.u != nullptr && keep.u->refcount == 1 && keep.size() == size && keep.type() == type;
  if (!free) keep = cv::Mat(size, type);
  return keep;
}

Status validate_input(const FusionInput& in) {
  if (in.frame == nullptr) return make_error(ErrorCode::kInvalidInput, "fusion: no rectified frame");
  if (in.disparity == nullptr) return make_error(ErrorCode::kInvalidInput, "fusion: no disparity map");
  const pipeline::RectifiedGeometry& g = in.frame->geometry;
  if (!(g.f_px > 0) || !(g.baseline_m > 0) || g.size.width <= 0 || g.size.height <= 0) {
    return make_error(ErrorCode::kInvalidInput,
                      "fusion: geometry needs a positive focal length, baseline and size");
  }
  const cv::Mat& grey = in.frame->left_grey;
  if (grey.empty() || grey.type() != CV_8UC1 || grey.size() != g.size) {
    return make_error(ErrorCode::kInvalidInput, "fusion: left_grey must be CV_8UC1 of the geometry's size " +
                                                    std::to_string(g.size.width) + "x" +
                                                    std::to_string(g.size.height));
  }
  const cv::Mat& d = in.disparity->disparity;
  if (d.empty() || d.type() != CV_32FC1 || d.size() != g.size) {
    return make_error(ErrorCode::kInvalidInput, "fusion: disparity must be CV_32FC1 of the frame's size " +
                                                    std::to_string(g.size.width) + "x" +
                                                    std::to_string(g.size.height));
  }
  return {};
}

GlobalModel::GlobalModel(const FusionConfig& config) : config_(config) {}

void GlobalModel::clear() {
  points_.clear();
  next_.clear();
  prev_grey_.release();
}

Status GlobalModel::predict(const FusionInput& in) {
  if (auto s = validate_input(in); !s) return s;
  const pipeline::RectifiedFrame& f = *in.frame;
  if (predicted_ && f.index == predicted_index_ && f.t == predicted_t_) return {};

  stats_ = ModelFrameStats{};
  const int scale = config_.model_downscale;
  if (scale != 1 && scale != 2) {
    return make_error(ErrorCode::kInvalidInput,
                      "fusion: model_downscale must be 1 or 2, not " + std::to_string(scale));
  }
  const cv::Size input = f.geometry.size;
  const cv::Size size(input.width / scale, input.height / scale);
  if (size.width < 2 || size.height < 2) {
    return make_error(ErrorCode::kInvalidInput,
                      "fusion: image too small for model_downscale " + std::to_string(scale));
  }
  if (input != input_size_ || scale != scale_) {
    // A new resolution (or the first frame): the buffers are sized once per resolution.
    input_size_ = input;
    scale_ = scale;
    size_ = size;
    clear();
    capacity_ = static_cast<std::size_t>(std::max(1.0f, config_.capacity_per_pixel) *
                                         static_cast<float>(size.area()));
    points_.reserve(capacity_);
    next_.reserve(capacity_);
    fusion_map_.create(size, CV_32SC1);
    zbuf_.create(size, CV_32FC1);
    colour_diff_.create(size, CV_32FC1);
    assoc_.create(size, CV_8UC1);
    splat_.create(size, CV_32FC1);
    if (scale > 1) {
      grey_.create(size, CV_8UC1);
      disp_.create(size, CV_32FC1);
    }
  }
  // A model pixel's centre is the centre of its input block: input x = scale * (x_m + 0.5) - 0.5.
  const float s = static_cast<float>(scale);
  fx_ = static_cast<float>(f.geometry.f_px) / s;
  inv_f_ = 1.0f / fx_;
  cx_ = (static_cast<float>(f.geometry.cx) + 0.5f) / s - 0.5f;
  cy_ = (static_cast<float>(f.geometry.cy) + 0.5f) / s - 0.5f;
  fb_ = static_cast<float>(f.geometry.f_px * f.geometry.baseline_m) / s;
  if (motion_trusted(in.motion, config_.min_motion_confidence)) {
    T_curr_prev_ = in.motion->T_curr_prev.matrix().cast<float>();
    const Eigen::Matrix3f R = T_curr_prev_.topLeftCorner<3, 3>();
    const Eigen::Vector3f tr = T_curr_prev_.topRightCorner<3, 1>();
    for (ModelPoint& p : points_) p.p_cam = R * p.p_cam + tr;
  } else {
    // Never fuse against a model moved by a motion nobody trusts: start over from this frame.
    T_curr_prev_.setIdentity();
    if (!points_.empty()) {
      stats_.reset = true;
      ++resets_;
    }
    clear();
  }
  reduce_inputs(f.left_grey, in.disparity->disparity);
  build_fusion_map();
  associate_pixels(grey_, disp_);
  predicted_ = true;
  predicted_index_ = f.index;
  predicted_t_ = f.t;
  return {};
}

void GlobalModel::reduce_inputs(const cv::Mat& grey, const cv::Mat& disparity) {
  if (scale_ == 1) {
    grey_ = grey;  // headers: the frame outlives predict() and fuse()
    disp_ = disparity;
    return;
  }
  // The mean of each 2x2 block (an odd last row / column of the input is left out).
  const cv::Rect even(0, 0, 2 * size_.width, 2 * size_.height);
  cv::resize(grey(even), grey_, size_, 0, 0, cv::INTER_AREA);
  const float spread = config_.max_block_spread_px;
  for (int v = 0; v < size_.height; ++v) {
    const float* r0 = disparity.ptr<float>(2 * v);
    const float* r1 = disparity.ptr<float>(2 * v + 1);
    float* out = disp_.ptr<float>(v);
    for (int u = 0; u < size_.width; ++u) {
      const float d[4] = {r0[2 * u], r0[2 * u + 1], r1[2 * u], r1[2 * u + 1]};
      // Branch-free, so the loop vectorizes: invalid samples count nowhere.
      float sum = 0, lo = std::numeric_limits<float>::max(), hi = 0;
      int n = 0;
      for (const float x : d) {
        const bool ok = x > 0;
        sum += ok ? x : 0.0f;
        lo = std::min(lo, ok ? x : std::numeric_limits<float>::max());
        hi = std::max(hi, ok ? x : 0.0f);
        n += ok ? 1 : 0;
      }
      // Half of the block at least, on one surface; the mean halves for the model's pixel size.
      out[u] = n >= 2 && hi - lo <= spread ? 0.5f * sum / static_cast<float>(n) : 0.0f;
    }
  }
}

void GlobalModel::build_fusion_map() {
  fusion_map_.setTo(-1);
  zbuf_.setTo(std::numeric_limits<float>::infinity());
  const float fx = fx_, cx = cx_, cy = cy_;
  const int w = size_.width, h = size_.height;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    ModelPoint& p = points_[i];
    p.measured = 0;
    p.drop = 0;
    p.on_map = 0;
    const float z = p.p_cam.z();
    int u = -1, v = -1;
    if (z > 1e-3f) {
      const float inv_z = 1.0f / z;
      u = round_px(fx * p.p_cam.x() * inv_z + cx);
      v = round_px(fx * p.p_cam.y() * inv_z + cy);
    }
    if (u < 0 || v < 0 || u >= w || v >= h) continue;
    float& zb = zbuf_.at<float>(v, u);
    int& idx = fusion_map_.at<int>(v, u);
    // One point a pixel. Two points of one surface (rounding sends both here): the better tracked
    // one is associated. Else the nearer one is what the camera sees.
    bool wins = idx < 0;
    if (!wins) {
      const ModelPoint& o = points_[static_cast<std::size_t>(idx)];
      const float tol = merge_tolerance_m(z);
      const bool same_surface = (o.p_cam - p.p_cam).squaredNorm() < tol * tol;
      wins =
          same_surface ? (p.confidence > o.confidence || (p.confidence == o.confidence && z < zb)) : z < zb;
    }
    if (wins) {
      if (idx >= 0) points_[static_cast<std::size_t>(idx)].on_map = 0;
      zb = z;
      idx = static_cast<int>(i);
      p.on_map = 1;
    }
  }
}

void GlobalModel::associate_pixels(const cv::Mat& grey, const cv::Mat& disparity) {
  const bool have_prev = !prev_grey_.empty() && prev_grey_.size() == grey.size();
  for (int v = 0; v < grey.rows; ++v) {
    const int* mrow = fusion_map_.ptr<int>(v);
    const std::uint8_t* grow = grey.ptr<std::uint8_t>(v);
    const float* drow = disparity.ptr<float>(v);
    float* crow = colour_diff_.ptr<float>(v);
    std::uint8_t* arow = assoc_.ptr<std::uint8_t>(v);
    for (int u = 0; u < grey.cols; ++u) {
      const int idx = mrow[u];
      crow[u] = -1;
      const Measurement me = measurement(u, v, drow[u]);
      if (!me.valid) {
        arow[u] = static_cast<std::uint8_t>(Association::kNoMeasurement);
        continue;
      }
      if (idx < 0) {
        arow[u] = static_cast<std::uint8_t>(Association::kNoPoint);
        continue;
      }
      const ModelPoint& p = points_[static_cast<std::size_t>(idx)];
      float before = -1;
      if (have_prev && p.uv_prev.x() >= 0) {
        // The flow of this pixel is the point's: its previous pixel, plus the rounding offset of
        // the point's projection to this pixel's centre.
        const float inv_z = 1.0f / p.p_cam.z();
        const float du = static_cast<float>(u) - (fx_ * p.p_cam.x() * inv_z + cx_);
        const float dv = static_cast<float>(v) - (fx_ * p.p_cam.y() * inv_z + cy_);
        before = sample_bilinear(prev_grey_, p.uv_prev.x() + du, p.uv_prev.y() + dv);
      }
      if (before < 0) before = p.grey;
      crow[u] = std::abs(static_cast<float>(grow[u]) - before);
      arow[u] = static_cast<std::uint8_t>(associate(u, v, idx, me.p_cam));
    }
  }
}

Result<FusedFrame> GlobalModel::fuse(const FusionInput& in, const cv::Mat& dynamic) {
  if (auto s = validate_input(in); !s) return s.error();
  const pipeline::RectifiedFrame& f = *in.frame;
  if (!predicted_ || f.index != predicted_index_ || f.t != predicted_t_) {
    return make_error(ErrorCode::kInternal, "fusion: fuse() before predict() on this frame");
  }
  const pipeline::RectifiedGeometry& g = f.geometry;
  if (!dynamic.empty() && (dynamic.type() != CV_8UC1 || dynamic.size() != g.size)) {
    return make_error(ErrorCode::kInvalidInput, "fusion: dynamic map must be CV_8UC1 of the frame's size");
  }
  const float fx = fx_, cx = cx_, cy = cy_;
  const int w = size_.width, h = size_.height, sc = scale_;
  const std::uint16_t min_conf = config_.min_confidence;

  for (int v = 0; v < h; ++v) {
    const float* drow = disp_.ptr<float>(v);
    const std::uint8_t* grow = grey_.ptr<std::uint8_t>(v);
    int* mrow = fusion_map_.ptr<int>(v);
    const std::uint8_t* arow = assoc_.ptr<std::uint8_t>(v);
    // The dynamic map is at input size: a model pixel reads its block's top-left pixel.
    const std::uint8_t* dynrow = dynamic.empty() ? nullptr : dynamic.ptr<std::uint8_t>(v * sc);
    for (int u = 0; u < w; ++u) {
      const auto a = static_cast<Association>(arow[u]);
      if (a == Association::kNoMeasurement) continue;
      const Eigen::Vector3f m = measurement(u, v, drow[u]).p_cam;
      const bool in_voi = config_.voi.contains(m.x(), m.y(), m.z());
      const float grey = grow[u];
      const std::uint8_t dyn = (dynrow != nullptr && dynrow[u * sc] != 0) ? 1 : 0;
      const int idx = mrow[u];
      if (idx < 0) {
        if (!in_voi) continue;
        if (points_.size() >= capacity_) {
          ++stats_.rejected_full;
          continue;
        }
        mrow[u] = static_cast<int>(points_.size());
        points_.push_back(new_point(m, grey, dyn));
        ++stats_.added;
        continue;
      }
      ModelPoint& p = points_[static_cast<std::size_t>(idx)];
      if (a == Association::kFuse) {
        // 3-D mean of the fused measurements (a running average once max_mean_weight is reached).
        // On a dynamic pixel the surface moves: the point follows the measurement instead.
        const float n =
            dyn != 0 ? 0.0f
                     : static_cast<float>(std::min<std::uint16_t>(p.confidence, config_.max_mean_weight));
        const float k = 1.0f / (n + 1.0f);
        p.p_cam += k * (m - p.p_cam);
        p.grey += k * (grey - p.grey);
        p.confidence = saturating_inc(p.confidence);
        p.misses = 0;
        p.measured = 1;
        p.dynamic = dyn;
        ++stats_.merged;
        continue;
      }
      if (a == Association::kConflict && (p.p_cam - m).norm() < merge_tolerance_m(m.z()))
        ++stats_.conflicts_near;
      // A tracked static point on a static pixel that does not explain the measurement is kept
      // against what is likely a stereo outlier, unless it happens again: then the point is a
      // ghost the camera sees through, or something new stands in front of it.
      p.misses = static_cast<std::uint8_t>(std::min(255, p.misses + 1));
      if (p.confidence >= 2 && p.dynamic == 0 && dyn == 0 && p.misses < config_.max_misses) {
        ++stats_.kept_against_outlier;
        continue;
      }
      // What the camera now sees on this pixel replaces the point.
      if (!in_voi) {
        p.drop = 1;
        continue;
      }
      p = new_point(m, grey, dyn);
      ++stats_.replaced;
    }
  }

  // The soft reset; points that were there before this frame age by one.
  auto survives = [&](ModelPoint& p) {
    if (p.fresh != 0) {
      p.fresh = 0;
    } else {
      p.age = saturating_inc(p.age);
    }
    // A point off the map (outside the image, hidden, or beaten by a better point of its surface)
    // cannot be tracked this frame; it is kept a while (it may come back), then dropped.
    p.unseen = p.on_map != 0 ? 0 : saturating_inc(p.unseen);
    if (p.drop != 0) {
      ++stats_.dropped_hidden;  // contradicted by a measurement outside the VOI
      return false;
    }
    if (!config_.voi.contains(p.p_cam.x(), p.p_cam.y(), p.p_cam.z())) {
      ++stats_.dropped_voi;
      return false;
    }
    if (p.dynamic != 0 && p.measured == 0) {
      ++stats_.dropped_dynamic;  // artefacts of moving objects do not stay behind them
      return false;
    }
    if (p.confidence < min_conf && p.age >= config_.confirm_within_frames) {
      ++stats_.dropped_unconfirmed;
      return false;
    }
    if (p.unseen > config_.max_unseen_frames) {
      ++stats_.dropped_unseen;
      return false;
    }
    return true;
  };
  // The survivors are stored in the order of their pixels (the points off the map after them),
  // so that next frame's per-pixel passes walk the model nearly in memory order.
  next_.clear();
  for (int v = 0; v < h; ++v) {
    const int* mrow = fusion_map_.ptr<int>(v);
    const std::uint8_t* dynrow = dynamic.empty() ? nullptr : dynamic.ptr<std::uint8_t>(v * sc);
    for (int u = 0; u < w; ++u) {
      if (mrow[u] < 0) continue;
      ModelPoint& p = points_[static_cast<std::size_t>(mrow[u])];
      // Superpixel labels hold for every point on them, measured or not (an unmeasured point has
      // not moved since the map was built: its pixel is this one); points out of view keep theirs.
      if (dynrow != nullptr && p.measured == 0) p.dynamic = dynrow[u * sc] != 0 ? 1 : 0;
      if (survives(p)) next_.push_back(p);
    }
  }
  for (ModelPoint& p : points_) {
    if (p.on_map == 0 && survives(p)) next_.push_back(p);
  }
  points_.swap(next_);

  FusedFrame result;
  result.t = f.t;
  result.index = f.index;
  result.model_reset = stats_.reset;
  splat_.setTo(0);
  result.points.reserve(points_.size());
  // The segmentation set's pixels are at input size: model coordinate x is input s * (x + 0.5) - 0.5.
  const float s = static_cast<float>(sc), s_off = 0.5f * s - 0.5f;
  const int wi = g.size.width, hi = g.size.height;
  for (ModelPoint& p : points_) {
    const float z = p.p_cam.z();
    const bool confident = p.confidence >= min_conf;
    if (confident) ++result.confident_points;
    if (p.dynamic != 0) ++result.dynamic_points;
    const Eigen::Vector2f uv_before = p.uv_prev;  // this point's pixel in the previous frame
    p.uv_prev = {-1, -1};
    if (z <= 1e-3f) continue;
    const float inv_z = 1.0f / z;
    const float uf = fx * p.p_cam.x() * inv_z + cx, vf = fx * p.p_cam.y() * inv_z + cy;
    p.uv_prev = {uf, vf};  // where the next frame's colour difference map samples this frame
    const int u = round_px(uf), v = round_px(vf);
    // Only what the camera sees now: a point off the fusion map is hidden behind a nearer one (or
    // has a better point of its surface on its pixel) and would show through what stands in front.
    if (p.on_map == 0 || u < 0 || v < 0 || u >= w || v >= h) continue;
    if (confident) {
      // A point stands for the surface patch its first model pixel saw (z0 / f wide): drawn with
      // that footprint (half a pixel more for the rounding of its position), so a surface seen from
      // nearer than when it was first measured stays closed instead of breaking into dots.
      const float hs = std::min(kMaxSplatHalfPx, 0.5f * p.z_created / z + 0.25f);
      const int u0 = std::max(0, static_cast<int>(std::ceil(uf - hs))),
                u1 = std::min(w - 1, static_cast<int>(std::floor(uf + hs)));
      const int v0 = std::max(0, static_cast<int>(std::ceil(vf - hs))),
                v1 = std::min(h - 1, static_cast<int>(std::floor(vf + hs)));
      for (int vv = v0; vv <= v1; ++vv) {
        float* drow = splat_.ptr<float>(vv);
        for (int uu = u0; uu <= u1; ++uu) {
          if (drow[uu] == 0 || z < drow[uu]) drow[uu] = z;
        }
      }
    }
    if ((confident && p.dynamic == 0) || p.dynamic != 0) {
      result.points.push_back(SegmentationPoint{
          p.p_cam,
          static_cast<float>(p.confidence),
          p.dynamic != 0,
          {std::clamp(round_px(s * uf + s_off), 0, wi - 1), std::clamp(round_px(s * vf + s_off), 0, hi - 1)},
          uv_before.x() >= 0 ? cv::Point2f(s * uv_before.x() + s_off, s * uv_before.y() + s_off)
                             : cv::Point2f(-1, -1)});
    }
  }
  // The fused depth at input size: each model pixel is its sc x sc block (an odd last row or
  // column of the input, outside every block, stays 0).
  result.depth_m = reuse_output(depth_out_, g.size, CV_32FC1);
  for (int v = 0; v < hi; ++v) {
    float* orow = result.depth_m.ptr<float>(v);
    if (v / sc >= h) {
      std::fill(orow, orow + wi, 0.0f);
      continue;
    }
    const float* srow = splat_.ptr<float>(v / sc);
    if (sc == 2) {
      for (int u = 0; u < w; ++u) orow[2 * u] = orow[2 * u + 1] = srow[u];
    } else {
      std::copy(srow, srow + w, orow);
    }
    std::fill(orow + w * sc, orow + wi, 0.0f);
  }
  result.model_points = points_.size();
  grey_.copyTo(prev_grey_);
  return result;
}

}  // namespace sov::fusion
