#include "sov/pipeline/disparity_stage.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace sov::pipeline {

namespace {

int round_num_disparities(int n) {
  return std::clamp((n + 15) / 16 * 16, 16, 1024);
}

/// Two half-resolution neighbours of one full-resolution coordinate and the weight of the second.
/// Pixel centres: full x maps to half (x + 0.5) / 2 - 0.5 = x / 2 - 0.25.
struct Taps {
  int i0, i1;
  float a;
};

std::vector<Taps> make_taps(int full, int half) {
  std::vector<Taps> taps(static_cast<std::size_t>(full));
  for (int x = 0; x < full; ++x) {
    const float f = 0.5f * static_cast<float>(x) - 0.25f;
    const float fl = std::floor(f);
    const int i = static_cast<int>(fl);
    taps[static_cast<std::size_t>(x)] = {std::clamp(i, 0, half - 1), std::clamp(i + 1, 0, half - 1), f - fl};
  }
  return taps;
}

/// One upsampled output row (every 2nd pixel, parity) from two padded half-resolution rows: output i
/// blends the 2x2 samples at padded columns c = i + c_off (weight 1 - ax) and c + 1 (weight ax), rows
/// 0 (weight 1 - wy1) and 1 (wy1). Written without branches (selects only, every arithmetic done
/// unconditionally) so that it vectorizes under the default -ftrapping-math.
void blend_row(float* __restrict dst, const float* __restrict pd0, const float* __restrict pd1,
               const float* __restrict pg0, const float* __restrict pg1, const float* __restrict gfull, int n,
               int c_off, float ax, int parity, float wy1) {
  const float wy0 = 1.0f - wy1;
  const float w00 = (1 - ax) * wy0, w01 = ax * wy0, w10 = (1 - ax) * wy1, w11 = ax * wy1;
  for (int i = 0; i < n; ++i) {
    const int c = i + c_off;
    const float g = gfull[2 * i + parity];
    const float d0 = pd0[c], d1 = pd0[c + 1], d2 = pd1[c], d3 = pd1[c + 1];
    // The valid sample whose grey value best matches the full-resolution pixel picks the surface.
    const float a0 = std::fabs(pg0[c] - g), a1 = std::fabs(pg0[c + 1] - g);
    const float a2 = std::fabs(pg1[c] - g), a3 = std::fabs(pg1[c + 1] - g);
    // (An invalid sample is pushed out by adding a constant: a select between a0 and a constant
    // lets the compiler sink a0's subtraction into a branch, which then does not vectorize.)
    const float e0 = a0 + (d0 > 0.0f ? 0.0f : 1e9f), e1 = a1 + (d1 > 0.0f ? 0.0f : 1e9f);
    const float e2 = a2 + (d2 > 0.0f ? 0.0f : 1e9f), e3 = a3 + (d3 > 0.0f ? 0.0f : 1e9f);
    const float b01 = e1 < e0 ? d1 : d0, e01 = e1 < e0 ? e1 : e0;
    const float b23 = e3 < e2 ? d3 : d2, e23 = e3 < e2 ? e3 : e2;
    const float best = e23 < e01 ? b23 : b01;
    // Samples of that surface (within 1 half-resolution px) are blended bilinearly.
    const float m0 = ((d0 > 0.0f) & (std::fabs(d0 - best) <= 1.0f)) ? w00 : 0.0f;
    const float m1 = ((d1 > 0.0f) & (std::fabs(d1 - best) <= 1.0f)) ? w01 : 0.0f;
    const float m2 = ((d2 > 0.0f) & (std::fabs(d2 - best) <= 1.0f)) ? w10 : 0.0f;
    const float m3 = ((d3 > 0.0f) & (std::fabs(d3 - best) <= 1.0f)) ? w11 : 0.0f;
    const float wsum = m0 + m1 + m2 + m3;
    const float sum = m0 * d0 + m1 * d1 + m2 * d2 + m3 * d3;
    // wsum is 0 only when no sample is valid (every weight is > 0): the output is then 0.
    dst[i] = 2.0f * sum / (wsum > 1e-6f ? wsum : 1e-6f);
  }
}

}  // namespace

DisparityStage::DisparityStage(const DisparityConfig& c, double budget_ms)
    : Stage("disparity", budget_ms), config_(c) {
  const int range = round_num_disparities(c.num_disparities);
  match_disparities_ = c.half_resolution ? round_num_disparities((range + 1) / 2) : range;
  num_disparities_ = c.half_resolution ? 2 * match_disparities_ : match_disparities_;
  const int bs = std::max(1, c.block_size | 1);
  sgbm_ = cv::StereoSGBM::create(/*minDisparity=*/0, match_disparities_, bs, c.p1 * bs * bs, c.p2 * bs * bs,
                                 c.disp12_max_diff, c.pre_filter_cap, c.uniqueness_ratio, c.speckle_window,
                                 c.speckle_range,
                                 c.three_way ? cv::StereoSGBM::MODE_SGBM_3WAY : cv::StereoSGBM::MODE_SGBM);
}

Result<DisparityFrame> DisparityStage::process(const RectifiedFrame& in) {
  const cv::Mat& l = in.left_grey;
  const cv::Mat& r = in.right_grey;
  if (l.empty() || r.empty()) return make_error(ErrorCode::kInvalidInput, "disparity: missing grey images");
  if (l.type() != CV_8UC1 || r.type() != CV_8UC1 || l.size() != r.size()) {
    return make_error(ErrorCode::kInvalidInput, "disparity: the grey images must be CV_8UC1 of one size");
  }
  const int min_side = config_.half_resolution ? 4 : 2;
  if (l.cols < min_side || l.rows < min_side) {
    return make_error(ErrorCode::kInvalidInput,
                      "disparity: image smaller than " + std::to_string(min_side) + " px");
  }
  try {
    const cv::Mat* ml = &l;
    const cv::Mat* mr = &r;
    if (config_.half_resolution) {
      // Exact 2x2 averaging: an odd last row/column is dropped here and extrapolated by the upsampling.
      const cv::Rect even(0, 0, l.cols & ~1, l.rows & ~1);
      cv::resize(l(even), small_left_, cv::Size(even.width / 2, even.height / 2), 0, 0, cv::INTER_AREA);
      cv::resize(r(even), small_right_, cv::Size(even.width / 2, even.height / 2), 0, 0, cv::INTER_AREA);
      ml = &small_left_;
      mr = &small_right_;
    }
    if (config_.pad_left_border) {
      const int pad = match_disparities_;
      cv::copyMakeBorder(*ml, padded_left_, 0, 0, pad, 0, cv::BORDER_REPLICATE);
      cv::copyMakeBorder(*mr, padded_right_, 0, 0, pad, 0, cv::BORDER_REPLICATE);
      sgbm_->compute(padded_left_, padded_right_, raw_);  // raw_ keeps its size: no reallocation
    } else {
      sgbm_->compute(*ml, *mr, raw_);
    }
    const int pad = config_.pad_left_border ? match_disparities_ : 0;
    // SGBM gives fixed point with 4 fractional bits; invalid pixels are (minDisparity - 1) * 16.
    raw_.colRange(pad, raw_.cols).convertTo(match_disp_, CV_32F, 1.0 / 16.0);
    cv::threshold(match_disp_, match_disp_, 0.0, 0.0, cv::THRESH_TOZERO);
    if (config_.min_texture > 0) {
      // Mean |d/dx| (Sobel) of the matched left image over the window; textureless pixels lose theirs.
      cv::Sobel(*ml, texture_, CV_16S, 1, 0, 3);
      texture_ = cv::abs(texture_);
      cv::boxFilter(texture_, texture_f_, CV_32F, cv::Size(config_.texture_window, config_.texture_window));
      match_disp_.setTo(0.0f, texture_f_ < config_.min_texture);
    }
    DisparityFrame out;
    out.t = in.t;
    out.index = in.index;
    out.geometry = in.geometry;
    out.disparity =
        config_.half_resolution ? upsample_disparity_x2(match_disp_, small_left_, l) : match_disp_.clone();
    if (config_.refine_window > 0) {
      const RefineParams params{config_.refine_window, config_.refine_blur_sigma, config_.refine_min_texture,
                                config_.refine_max_step_px};
      refine_subpixel(out.disparity, l, r, params, refine_);
    }
    if (config_.fill_max_gap_px > 0)
      fill_small_row_gaps(out.disparity, config_.fill_max_gap_px, config_.fill_max_step_px);
    return out;
  } catch (const cv::Exception& e) {
    return make_error(ErrorCode::kInternal, "disparity: " + e.err);
  }
}

cv::Mat upsample_disparity_x2(const cv::Mat& disparity_half, const cv::Mat& guide_half,
                              const cv::Mat& guide_full) {
  CV_Assert(disparity_half.type() == CV_32FC1 && guide_half.type() == CV_8UC1 &&
            guide_full.type() == CV_8UC1);
  CV_Assert(disparity_half.size() == guide_half.size() && !disparity_half.empty());
  const int w = guide_full.cols, h = guide_full.rows, wh = disparity_half.cols;
  // The half-resolution map is of the even-cropped pair: an odd last column/row is extrapolated.
  CV_Assert(w / 2 == wh && h / 2 == disparity_half.rows);
  const int half_out = (w + 1) / 2;
  const int padded = half_out + 2;  // >= wh + 2: replicated samples cover an odd last column
  const std::vector<Taps> ty = make_taps(h, disparity_half.rows);
  cv::Mat out(h, w, CV_32FC1);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    // Half-resolution rows with one replicated sample on each side, as float, so that full column
    // 2i reads half columns i-1, i and 2i+1 reads i, i+1 at contiguous offsets (vectorizes).
    std::vector<float> buf(6 * static_cast<std::size_t>(padded) + static_cast<std::size_t>(w + 1));
    float* pd0 = buf.data();
    float* pd1 = pd0 + padded;
    float* pg0 = pd1 + padded;
    float* pg1 = pg0 + padded;
    float* even = pg1 + padded;
    float* odd = even + padded;
    float* gfull = odd + padded;
    auto load = [wh, padded](float* dst, const auto* src) {
      for (int i = 0; i < wh; ++i) dst[i + 1] = static_cast<float>(src[i]);
      dst[0] = dst[1];
      for (int i = wh + 1; i < padded; ++i) dst[i] = dst[wh];
    };
    for (int y = rows.start; y < rows.end; ++y) {
      const Taps& t = ty[static_cast<std::size_t>(y)];
      load(pd0, disparity_half.ptr<float>(t.i0));
      load(pd1, disparity_half.ptr<float>(t.i1));
      load(pg0, guide_half.ptr<std::uint8_t>(t.i0));
      load(pg1, guide_half.ptr<std::uint8_t>(t.i1));
      const std::uint8_t* gf = guide_full.ptr<std::uint8_t>(y);
      for (int x = 0; x < w; ++x) gfull[x] = static_cast<float>(gf[x]);
      gfull[w] = gfull[w - 1];
      // Full x = 2i maps to half i - 0.25 (columns i-1, i; padded offset i), x = 2i+1 to i + 0.25.
      const float wy1 = t.a;
      blend_row(even, pd0, pd1, pg0, pg1, gfull, half_out, 0, 0.75f, 0, wy1);
      blend_row(odd, pd0, pd1, pg0, pg1, gfull, half_out, 1, 0.25f, 1, wy1);
      float* o = out.ptr<float>(y);
      for (int i = 0; i < w / 2; ++i) {
        o[2 * i] = even[i];
        o[2 * i + 1] = odd[i];
      }
      if (w % 2) o[w - 1] = even[w / 2];
    }
  });
  return out;
}

void refine_subpixel(cv::Mat& disparity, const cv::Mat& left_grey, const cv::Mat& right_grey,
                     const RefineParams& params, RefineBuffers& buf) {
  CV_Assert(disparity.type() == CV_32FC1 && left_grey.type() == CV_8UC1 && right_grey.type() == CV_8UC1);
  CV_Assert(disparity.size() == left_grey.size() && left_grey.size() == right_grey.size());
  CV_Assert(params.window > 0 && params.blur_sigma >= 0.0f && params.max_step_px > 0.0f);
  const int w = disparity.cols, h = disparity.rows;
  if (w < 3) return;
  // Both images are smoothed alike (an equal blur does not move the match): on weakly textured
  // surfaces the pixel noise (~1.7 grey levels on the simulator) is as large as the texture's
  // gradient, inflates sum(g g) and so shrinks every step towards SGM's estimate, which on a
  // slanted surface is biased (SGBM_3WAY's only vertical path runs top-down and lags the
  // disparity growing down the ground plane: -0.3 px at 30-45 px).
  left_grey.convertTo(buf.left, CV_32F);
  right_grey.convertTo(buf.right, CV_32F);
  if (params.blur_sigma > 0.0f) {
    const int k = 2 * static_cast<int>(std::ceil(2.0f * params.blur_sigma)) + 1;  // +- 2 sigma
    cv::GaussianBlur(buf.left, buf.left_smooth, cv::Size(k, k), params.blur_sigma, params.blur_sigma,
                     cv::BORDER_REPLICATE);
    cv::GaussianBlur(buf.right, buf.right_smooth, cv::Size(k, k), params.blur_sigma, params.blur_sigma,
                     cv::BORDER_REPLICATE);
  } else {
    buf.left.copyTo(buf.left_smooth);
    buf.right.copyTo(buf.right_smooth);
  }
  // Reused between frames of one size: fresh large buffers cost a page fault per 4 KiB each frame.
  // Channels: g * e and g * g, box-filtered in one pass.
  buf.products.create(h, w, CV_32FC2);
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    std::vector<float> warped(static_cast<std::size_t>(w));
    for (int v = rows.start; v < rows.end; ++v) {
      const float* d = disparity.ptr<float>(v);
      const float* r = buf.right_smooth.ptr<float>(v);
      const float* l = buf.left_smooth.ptr<float>(v);
      // The right image warped into the left one by the current disparity: R(u - d(u)), linear.
      for (int u = 0; u < w; ++u) {
        const float x =
            std::clamp(static_cast<float>(u) - std::max(d[u], 0.0f), 0.0f, static_cast<float>(w - 1));
        const int x0 = std::min(static_cast<int>(x), w - 2);
        const float a = x - static_cast<float>(x0);
        warped[static_cast<std::size_t>(u)] = (1.0f - a) * r[x0] + a * r[x0 + 1];
      }
      // Per pixel: g = dI/du (central differences, the mean of the warped right and the left
      // image's: less noise than either), e = warped - left. With d = d0 + delta,
      // R(u - d) ~ warped - delta * g, so the least-squares delta over a box is sum(g e) / sum(g g).
      float* pw = buf.products.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        const int up = std::min(u + 1, w - 1), um = std::max(u - 1, 0);
        const float g = 0.25f * (warped[static_cast<std::size_t>(up)] - warped[static_cast<std::size_t>(um)] +
                                 l[up] - l[um]);
        const float e = warped[static_cast<std::size_t>(u)] - l[u];
        pw[2 * u] = g * e;
        pw[2 * u + 1] = g * g;
      }
    }
  });
  const cv::Size box(params.window | 1, params.window | 1);
  // Not in place: OpenCV would copy the source into a fresh temporary every frame.
  cv::boxFilter(buf.products, buf.sums, -1, box, cv::Point(-1, -1), false, cv::BORDER_REPLICATE);
  // Texture: a mean squared gradient of at least min_texture (grey levels / px)^2 over the box.
  const float min_gg = params.min_texture * static_cast<float>(box.area());
  const float max_step = params.max_step_px;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      float* d = disparity.ptr<float>(v);
      const float* sum = buf.sums.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        const float num = sum[2 * u], den = sum[2 * u + 1];
        const float delta = num / std::max(den, std::max(min_gg, 1e-6f));
        const bool take = (d[u] > 0.0f) & (den >= min_gg) & (den > 0.0f) & (std::fabs(delta) <= max_step);
        d[u] = take ? std::max(d[u] + delta, 0.0f) : d[u];
      }
    }
  });
}

void fill_small_row_gaps(cv::Mat& disparity, int max_gap, float max_step) {
  CV_Assert(disparity.type() == CV_32FC1);
  cv::parallel_for_(cv::Range(0, disparity.rows), [&](const cv::Range& rows) {
    for (int v = rows.start; v < rows.end; ++v) {
      float* row = disparity.ptr<float>(v);
      int last_valid = -1;
      for (int u = 0; u < disparity.cols; ++u) {
        if (!(row[u] > 0.0f)) continue;
        const int gap = u - last_valid - 1;
        if (last_valid >= 0 && gap > 0 && gap <= max_gap && std::fabs(row[u] - row[last_valid]) <= max_step) {
          const float a = row[last_valid], b = row[u];
          for (int k = 1; k <= gap; ++k)
            row[last_valid + k] = a + (b - a) * static_cast<float>(k) / (gap + 1);
        }
        last_valid = u;
      }
    }
  });
}

cv::Mat encode_disparity_u16(const cv::Mat& disparity_f32) {
  cv::Mat out;
  // Saturating conversion: values above 255.99 px clip, <= 0 stays 0 (no disparity).
  disparity_f32.convertTo(out, CV_16U, 256.0);
  return out;
}

}  // namespace sov::pipeline
