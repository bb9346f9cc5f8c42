// The dense disparity stage on synthetic pairs with known, sub-pixel disparity.

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "sov/pipeline/disparity_stage.h"
#include "test_support.h"

namespace sov::pipeline {
namespace {

/// Bilinear sample of a CV_8UC1 texture at (x, y), clamped to its borders.
float sample(const cv::Mat& t, float x, float y) {
  x = std::clamp(x, 0.0f, static_cast<float>(t.cols - 1));
  y = std::clamp(y, 0.0f, static_cast<float>(t.rows - 1));
  const int x0 = std::min(static_cast<int>(x), t.cols - 2), y0 = std::min(static_cast<int>(y), t.rows - 2);
  const float ax = x - static_cast<float>(x0), ay = y - static_cast<float>(y0);
  auto at = [&](int yy, int xx) { return static_cast<float>(t.at<std::uint8_t>(yy, xx)); };
  return (1 - ay) * ((1 - ax) * at(y0, x0) + ax * at(y0, x0 + 1)) +
         ay * ((1 - ax) * at(y0 + 1, x0) + ax * at(y0 + 1, x0 + 1));
}

/// A rectified pair: a background plane of disparity bg(u) = bg0 + bg_slope * u (left-image
/// column u), and optionally a fronto-parallel box of disparity fg over left-image columns
/// [box.x, box.x + box.width) and its rows. Texture coordinates are left-image columns, so the right
/// image at u' shows the surface point whose left column u satisfies u - d(u) = u'.
struct Scene {
  cv::Mat left, right;
  cv::Mat truth;  ///< CV_32F, left image
};

Scene make_scene(int w, int h, float bg0, float bg_slope, cv::Rect box = {}, float fg = 0.0f) {
  const int margin = 256;  // texture beyond the image, for the shifted samples
  const cv::Mat tb = test::textured_image(w + 2 * margin, h, 7);
  const cv::Mat tf = test::textured_image(w + 2 * margin, h, 11);
  Scene s{cv::Mat(h, w, CV_8UC1), cv::Mat(h, w, CV_8UC1), cv::Mat(h, w, CV_32FC1)};
  auto in_box = [&](float u, int v) {
    return v >= box.y && v < box.y + box.height && u >= static_cast<float>(box.x) &&
           u < static_cast<float>(box.x + box.width);
  };
  const auto m = static_cast<float>(margin);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto uf = static_cast<float>(u);
      const bool fg_here = in_box(uf, v);
      s.left.at<std::uint8_t>(v, u) =
          cv::saturate_cast<std::uint8_t>(sample(fg_here ? tf : tb, uf + m, static_cast<float>(v)));
      s.truth.at<float>(v, u) = fg_here ? fg : bg0 + bg_slope * uf;
      // Right image column u: the box if it covers u + fg there, else the plane point with
      // ub - (bg0 + bg_slope * ub) = u.
      const float ufg = uf + fg;
      const float ub = (uf + bg0) / (1.0f - bg_slope);
      const bool box_seen = box.area() > 0 && in_box(ufg, v);
      s.right.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(
          box_seen ? sample(tf, ufg + m, static_cast<float>(v)) : sample(tb, ub + m, static_cast<float>(v)));
    }
  }
  return s;
}

RectifiedFrame frame_of(const Scene& s, double f_px = 700.0, double baseline_m = 0.15) {
  RectifiedFrame in;
  in.left_grey = s.left;
  in.right_grey = s.right;
  in.left = s.left;
  in.geometry = {f_px, s.left.cols / 2.0, s.left.rows / 2.0, baseline_m, s.left.size()};
  return in;
}

struct Errors {
  double median = 0, p95 = 0, valid = 0;
};

/// Absolute errors over the pixels of `roi`, and the fraction with a disparity.
Errors errors_in(const cv::Mat& est, const cv::Mat& truth, cv::Rect roi) {
  std::vector<double> e;
  int total = 0;
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    for (int u = roi.x; u < roi.x + roi.width; ++u) {
      ++total;
      const float d = est.at<float>(v, u);
      if (d > 0.0f) e.push_back(std::fabs(d - truth.at<float>(v, u)));
    }
  }
  Errors r;
  r.valid = static_cast<double>(e.size()) / std::max(total, 1);
  if (e.empty()) return r;
  std::sort(e.begin(), e.end());
  r.median = e[e.size() / 2];
  r.p95 = e[e.size() * 95 / 100];
  return r;
}

TEST(DisparityStage, RecoversSubPixelDisparityOfPlanes) {
  DisparityStage stage(DisparityConfig{}, 1e9);
  const int w = 640, h = 240;
  // The interior: away from the left band where the right image has no match and from the borders.
  const cv::Rect interior(48, 8, w - 64, h - 16);
  for (const auto& [d0, slope] : {std::pair{23.4f, 0.0f}, std::pair{40.7f, 0.0f}, std::pair{12.0f, 0.03f}}) {
    const Scene s = make_scene(w, h, d0, slope);
    auto out = stage.process(frame_of(s));
    ASSERT_TRUE(out.ok()) << out.error().message;
    const Errors e = errors_in(out->disparity, s.truth, interior);
    std::printf("plane d0 %.1f slope %.2f: median error %.3f px, p95 %.3f px, %.1f %% valid\n", d0, slope,
                e.median, e.p95, 100 * e.valid);
    EXPECT_GT(e.valid, 0.95) << "d0 " << d0 << " slope " << slope;
    // Sub-pixel: the median error is well below the 0.5 px of an integer matcher (measured
    // 0.037/0.041/0.038 px median, 0.11/0.15/0.16 px p95).
    EXPECT_LT(e.median, 0.2) << "d0 " << d0 << " slope " << slope;
    EXPECT_LT(e.p95, 0.75) << "d0 " << d0 << " slope " << slope;
  }
}

TEST(DisparityStage, OutputHasTheInputSizeForOddAndEvenSizes) {
  for (bool half : {true, false}) {
    DisparityConfig c;
    c.half_resolution = half;
    c.num_disparities = 64;
    DisparityStage stage(c, 1e9);
    for (const cv::Size size : {cv::Size(320, 120), cv::Size(321, 121), cv::Size(1242, 375)}) {
      const Scene s = make_scene(size.width, size.height, 10.0f, 0.0f);
      auto out = stage.process(frame_of(s));
      ASSERT_TRUE(out.ok()) << out.error().message;
      EXPECT_EQ(out->disparity.size(), size) << "half " << half;
      EXPECT_EQ(out->disparity.type(), CV_32FC1);
      // The last (extrapolated with odd sizes) column and row carry the plane's disparity too.
      std::vector<float> last;
      for (int v = 8; v < size.height - 8; ++v) last.push_back(out->disparity.at<float>(v, size.width - 1));
      for (int u = 48; u < size.width - 8; ++u) last.push_back(out->disparity.at<float>(size.height - 1, u));
      std::nth_element(last.begin(), last.begin() + static_cast<long>(last.size() / 2), last.end());
      EXPECT_NEAR(last[last.size() / 2], 10.0f, 0.25f) << "half " << half << " " << size;
    }
  }
}

TEST(DisparityStage, RejectsBadInput) {
  DisparityStage stage(DisparityConfig{}, 1e9);
  RectifiedFrame empty;
  EXPECT_FALSE(stage.process(empty).ok());
  RectifiedFrame mismatch;
  mismatch.left_grey = cv::Mat(100, 200, CV_8UC1, cv::Scalar(0));
  mismatch.right_grey = cv::Mat(100, 201, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(stage.process(mismatch).ok());
  RectifiedFrame colour;
  colour.left_grey = cv::Mat(100, 200, CV_8UC3, cv::Scalar(0));
  colour.right_grey = cv::Mat(100, 200, CV_8UC3, cv::Scalar(0));
  auto r = stage.process(colour);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidInput);
}

/// A near box in front of a far plane: the band of plane left of the box that the right camera
/// cannot see (as wide as the disparity difference).
struct OcclusionScene {
  static constexpr int kW = 640, kH = 240;
  static constexpr float kBg = 10.0f, kFg = 40.0f;
  const cv::Rect box{300, 40, 200, 160};
  const Scene s = make_scene(kW, kH, kBg, 0.0f, box, kFg);
  /// Left-image columns [box.x - 30, box.x) of the box's rows.
  cv::Rect band() const {
    return {box.x - static_cast<int>(kFg - kBg), box.y, static_cast<int>(kFg - kBg), box.height};
  }
};

TEST(DisparityStage, LeftRightCheckInvalidatesTheOccludedBand) {
  const OcclusionScene sc;
  DisparityStage stage(DisparityConfig{}, 1e9);
  auto out = stage.process(frame_of(sc.s));
  ASSERT_TRUE(out.ok()) << out.error().message;
  const cv::Mat& d = out->disparity;
  // Inside the band (2 px in from its ends, where half-resolution edges blur): mostly no disparity.
  const cv::Rect inner = sc.band() + cv::Point(2, 0) - cv::Size(4, 0);
  const Errors band = errors_in(d, sc.s.truth, inner);
  EXPECT_LT(band.valid, 0.25) << "the occluded band must be invalidated, not matched";
  // The visible plane and box are matched.
  EXPECT_GT(errors_in(d, sc.s.truth, cv::Rect(40, 40, 200, 160)).valid, 0.95);
  EXPECT_GT(errors_in(d, sc.s.truth, sc.box + cv::Point(4, 4) - cv::Size(8, 8)).valid, 0.95);
}

TEST(DisparityStage, HoleFillingNeverExtendsTheBackgroundOverANearObject) {
  const OcclusionScene sc;
  DisparityStage filling(DisparityConfig{}, 1e9);
  DisparityConfig no_fill_config;
  no_fill_config.fill_max_gap_px = 0;
  DisparityStage no_fill(no_fill_config, 1e9);
  ASSERT_GT(DisparityConfig{}.fill_max_gap_px, 0) << "the default design fills small gaps";
  auto out = filling.process(frame_of(sc.s));
  auto raw = no_fill.process(frame_of(sc.s));
  ASSERT_TRUE(out.ok() && raw.ok());
  const cv::Mat& d = out->disparity;
  // On the box, 3 px (one matching pixel and its rounding) in from its edges: the box's own
  // disparity only.
  const cv::Rect inner = sc.box + cv::Point(3, 3) - cv::Size(6, 6);
  const cv::Rect outer = sc.box - cv::Point(3, 3) + cv::Size(6, 6);
  int filled = 0, filled_wrong = 0, background_on_box = 0;
  for (int v = 0; v < OcclusionScene::kH; ++v) {
    for (int u = 0; u < OcclusionScene::kW; ++u) {
      const float x = d.at<float>(v, u);
      if (!(raw->disparity.at<float>(v, u) > 0.0f) && x > 0.0f) {
        ++filled;
        // A filled value is the surface that is there: never the far plane carried onto the box,
        // nor a depth between the two surfaces across the occluded band. (Within 3 px of the box's
        // edges the matcher itself may give either surface: edges are as sharp as the matching
        // resolution.)
        const bool at_edge = outer.contains({u, v}) && !inner.contains({u, v});
        if (!at_edge && std::fabs(x - sc.s.truth.at<float>(v, u)) > 3.0f) ++filled_wrong;
      }
      if (inner.contains({u, v}) && x > 0.0f && std::fabs(x - OcclusionScene::kFg) > 3.0f)
        ++background_on_box;
    }
  }
  EXPECT_EQ(filled_wrong, 0) << "of " << filled << " filled pixels";
  EXPECT_EQ(background_on_box, 0);
  // The occluded band stays a hole: its two sides (far plane, near box) differ by 30 px.
  const cv::Rect band_rows = sc.band() + cv::Point(2, 3) - cv::Size(4, 6);
  EXPECT_LT(errors_in(d, sc.s.truth, band_rows).valid, 0.25);
}

TEST(FillSmallRowGaps, FillsOnlyShortGapsBetweenSimilarDisparities) {
  cv::Mat row(1, 40, CV_32FC1, cv::Scalar(0));
  auto set = [&](int a, int b, float v) { row.colRange(a, b).setTo(v); };
  set(0, 5, 10.0f);    // gap [5, 9) of 4 px between 10 and 10.8: filled linearly
  set(9, 12, 10.8f);   // gap [12, 16) between 10.8 (far) and 40 (near): kept
  set(16, 20, 40.0f);  // gap [20, 32) of 12 px: longer than 8, kept
  set(32, 36, 40.0f);  // [36, 40): open at the border, kept
  fill_small_row_gaps(row, 8, 1.0f);
  for (int u = 5; u < 9; ++u) EXPECT_NEAR(row.at<float>(0, u), 10.0f + 0.8f * (u - 4) / 5.0f, 1e-5) << u;
  for (int u : {12, 13, 14, 15, 20, 25, 31, 36, 39}) EXPECT_EQ(row.at<float>(0, u), 0.0f) << u;
}

TEST(DisparityStage, FindsANearObstacleAtOneMetreOnTheDeviceRig) {
  // The device: 1280x720, f = 700 px, b = 0.15 m. A box at 1.0 m (disparity 105 px), and at 0.85 m
  // (123.5 px, near the end of the 128 px range), in front of a plane at 10 m (10.5 px).
  const double f = 700.0, b = 0.15;
  DisparityStage stage(DisparityConfig{}, 1e9);
  ASSERT_GE(stage.num_disparities(), 128);
  for (const double z : {1.0, 0.85}) {
    const auto d_near = static_cast<float>(f * b / z), d_far = static_cast<float>(f * b / 10.0);
    const cv::Rect box(500, 200, 300, 320);
    const Scene s = make_scene(1280, 720, d_far, 0.0f, box, d_near);
    auto out = stage.process(frame_of(s, f, b));
    ASSERT_TRUE(out.ok()) << out.error().message;
    const cv::Rect inner = box + cv::Point(4, 4) - cv::Size(8, 8);
    const Errors e = errors_in(out->disparity, s.truth, inner);
    EXPECT_GT(e.valid, 0.95) << z << " m";
    EXPECT_LT(e.median, 0.3) << z << " m";
    cv::Mat inside = out->disparity(inner).clone();
    std::vector<float> v(inside.begin<float>(), inside.end<float>());
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    EXPECT_NEAR(f * b / v[v.size() / 2], z, 0.01) << "metres";
  }
}

}  // namespace
}  // namespace sov::pipeline

namespace sov::pipeline {
namespace {

/// A ground-like pair: disparity d(v) = d0 + slope * v grows down the rows (the ground plane ahead),
/// a weak, smooth texture (Gaussian-blurred noise) and independent pixel noise in each image, as on
/// the simulator's ground (pixel noise ~1.7 grey levels, about as large as the texture's gradient).
Scene make_ground(int w, int h, float d0, float slope, double texture_sigma_px, double texture_grey,
                  double noise_grey, std::uint64_t seed) {
  const int margin = 256;
  cv::RNG rng(seed);
  cv::Mat tex(h, w + 2 * margin, CV_32FC1);
  rng.fill(tex, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), texture_sigma_px);
  cv::Scalar mean, sd;
  cv::meanStdDev(tex, mean, sd);
  tex = (tex - mean[0]) * (texture_grey / sd[0]) + 120.0;
  Scene s{cv::Mat(h, w, CV_32FC1), cv::Mat(h, w, CV_32FC1), cv::Mat(h, w, CV_32FC1)};
  for (int v = 0; v < h; ++v) {
    const float d = d0 + slope * static_cast<float>(v);
    const float* t = tex.ptr<float>(v);
    for (int u = 0; u < w; ++u) {
      const float x = static_cast<float>(u + margin) + d;  // right column u sees left column u + d
      const int x0 = static_cast<int>(std::floor(x));
      const float a = x - static_cast<float>(x0);
      s.left.at<float>(v, u) = t[u + margin];
      s.right.at<float>(v, u) = (1 - a) * t[x0] + a * t[x0 + 1];
      s.truth.at<float>(v, u) = d;
    }
  }
  cv::Mat noise(h, w, CV_32FC1);
  for (cv::Mat* img : {&s.left, &s.right}) {
    rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_grey);
    *img += noise;
    img->convertTo(*img, CV_8U);
  }
  return s;
}

/// Median of the signed errors (estimate - truth) over the pixels of `roi` with a disparity.
double signed_median_error(const cv::Mat& est, const cv::Mat& truth, cv::Rect roi) {
  std::vector<double> e;
  for (int v = roi.y; v < roi.y + roi.height; ++v)
    for (int u = roi.x; u < roi.x + roi.width; ++u)
      if (est.at<float>(v, u) > 0.0f) e.push_back(est.at<float>(v, u) - truth.at<float>(v, u));
  if (e.empty()) return 1e9;
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
  return e[e.size() / 2];
}

TEST(DisparityStage, NoSystematicBiasOnAWeaklyTexturedGroundPlane) {
  // SGBM_3WAY's only vertical path runs top-down: on weak texture its smoothness term makes the
  // estimate lag a disparity that grows down the rows, biasing it low (the simulated street's
  // ground: -0.3 px at 30-45 px). The sub-pixel step must take that out.
  DisparityConfig former;  // the sub-pixel step before the fix: 7 px box, no blur, steps <= 0.5 px
  former.refine_window = 7;
  former.refine_blur_sigma = 0.0f;
  former.refine_min_texture = 1.0f;
  former.refine_max_step_px = 0.5f;
  DisparityStage stage(DisparityConfig{}, 1e9), old_stage(former, 1e9);
  const int w = 640, h = 360;
  const cv::Rect interior(48, 16, w - 64, h - 32);
  // The simulator's ground slope (0.094 px per row at full resolution), two weak textures
  // (blur sigma px, grey levels standard deviation).
  const float d0 = 20.0f, slope = 0.094f;
  for (const auto& [ts, tg] : {std::pair{3.0, 4.0}, std::pair{6.0, 8.0}}) {
    const Scene s = make_ground(w, h, d0, slope, ts, tg, 1.7, 5);
    auto out = stage.process(frame_of(s));
    auto old_out = old_stage.process(frame_of(s));
    ASSERT_TRUE(out.ok() && old_out.ok());
    const double bias = signed_median_error(out->disparity, s.truth, interior);
    const double old_bias = signed_median_error(old_out->disparity, s.truth, interior);
    const Errors e = errors_in(out->disparity, s.truth, interior);
    std::printf(
        "ground texture %.0f px / %.0f grey: signed median error %+.3f px (former step %+.3f px), "
        "|error| median %.3f p95 %.3f, %.1f %% valid\n",
        ts, tg, bias, old_bias, e.median, e.p95, 100 * e.valid);
    // The scene provokes the bias: measured -0.13 / -0.16 px with the former step ...
    EXPECT_LT(old_bias, -0.08) << "texture " << ts << " px / " << tg << " grey";
    // ... and -0.023 / -0.017 px with the current one; the bound is below half the former bias.
    EXPECT_LT(std::fabs(bias), 0.06) << "texture " << ts << " px / " << tg << " grey";
    EXPECT_GT(e.valid, 0.95);
  }
}

}  // namespace
}  // namespace sov::pipeline
