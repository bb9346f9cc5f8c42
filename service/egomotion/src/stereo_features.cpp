#include "stereo_features.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace sov::egomotion::detail {

std::vector<cv::Point2f> detect_bucketed(cv::Size grey, const cv::Mat& half_deriv,
                                         const std::vector<cv::Point2f>& existing,
                                         const EgomotionConfig& config, int margin_px, Workspace& ws) {
  // Shi-Tomasi score at half resolution: a quarter of the cost, and the texture scale (2-6 px) at
  // which smooth surfaces still track well; FAST finds too few corners on such surfaces.
  // Shi-Tomasi score (smaller eigenvalue of the 5x5 structure tensor) from the pyramid's Scharr
  // derivatives, in integer-valued floats: cv::cornerMinEigenVal's scaled floats turn denormal on
  // flat regions (sky) and then run up to 5x slower (measured 2.3 against 10 ms at 640x360).
  const cv::Size hs = half_deriv.size();
  ws.gxx.create(hs, CV_32F);
  ws.gyy.create(hs, CV_32F);
  ws.gxy.create(hs, CV_32F);
  ws.score.create(hs, CV_32F);
  cv::Mat &gxx = ws.gxx, &gyy = ws.gyy, &gxy = ws.gxy, &score = ws.score;
  for (int y = 0; y < hs.height; ++y) {
    const cv::Vec2s* d = half_deriv.ptr<cv::Vec2s>(y);
    float* xx = gxx.ptr<float>(y);
    float* yy = gyy.ptr<float>(y);
    float* xy = gxy.ptr<float>(y);
    for (int x = 0; x < hs.width; ++x) {
      const float dx = d[x][0], dy = d[x][1];
      xx[x] = dx * dx;
      yy[x] = dy * dy;
      xy[x] = dx * dy;
    }
  }
  const cv::Size block(5, 5);
  cv::boxFilter(gxx, gxx, -1, block, cv::Point(-1, -1), /*normalize=*/false);
  cv::boxFilter(gyy, gyy, -1, block, cv::Point(-1, -1), false);
  cv::boxFilter(gxy, gxy, -1, block, cv::Point(-1, -1), false);
  float max_score = 0;
  for (int y = 0; y < hs.height; ++y) {
    const float* xx = gxx.ptr<float>(y);
    const float* yy = gyy.ptr<float>(y);
    const float* xy = gxy.ptr<float>(y);
    float* sc = score.ptr<float>(y);
    for (int x = 0; x < hs.width; ++x) {
      const float a = 0.5f * (xx[x] + yy[x]), b = 0.5f * (xx[x] - yy[x]);
      sc[x] = a - std::sqrt(b * b + xy[x] * xy[x]);
      max_score = std::max(max_score, sc[x]);
    }
  }
  // Scharr gives 32 g for a gradient of g grey levels/px; the tensor sums 25 pixels.
  const double g32 = 32.0 * config.min_corner_gradient;
  const double threshold = std::max(25.0 * g32 * g32, config.corner_quality * max_score);

  const int bw = config.bucket_px;
  const int cols = (grey.width + bw - 1) / bw;
  const int rows = (grey.height + bw - 1) / bw;
  std::vector<int> count(static_cast<std::size_t>(cols * rows), 0);
  // Occupancy at the minimum feature distance: a new corner must not land next to a tracked one.
  const int cell = std::max(1, config.min_feature_distance_px);
  const int ocols = (grey.width + cell - 1) / cell;
  const int orows = (grey.height + cell - 1) / cell;
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(ocols * orows), 0);
  for (const cv::Point2f& p : existing) {
    const int bx = std::clamp(static_cast<int>(p.x) / bw, 0, cols - 1);
    const int by = std::clamp(static_cast<int>(p.y) / bw, 0, rows - 1);
    ++count[static_cast<std::size_t>(by * cols + bx)];
    const int cx = std::clamp(static_cast<int>(p.x) / cell, 0, ocols - 1);
    const int cy = std::clamp(static_cast<int>(p.y) / cell, 0, orows - 1);
    for (int y = std::max(0, cy - 1); y <= std::min(orows - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(ocols - 1, cx + 1); ++x)
        occupied[static_cast<std::size_t>(y * ocols + x)] = 1;
  }

  // One new feature a bucket that has room: its best score, in one pass over the score image
  // (a minMaxLoc a bucket costs more in call overhead than the scan).
  const double sx = static_cast<double>(grey.width) / hs.width,
               sy = static_cast<double>(grey.height) / hs.height;
  const int hm = (margin_px + 1) / 2 + 1;  // margin at half resolution
  std::vector<float> best(count.size(), 0.f);
  std::vector<cv::Point> best_at(count.size(), cv::Point(-1, -1));
  std::vector<int> bucket_of_col(static_cast<std::size_t>(hs.width));
  for (int x = 0; x < hs.width; ++x)
    bucket_of_col[static_cast<std::size_t>(x)] = std::min(cols - 1, static_cast<int>((x + 0.5) * sx) / bw);
  for (int y = hm; y < hs.height - hm; ++y) {
    const int by = std::min(rows - 1, static_cast<int>((y + 0.5) * sy) / bw);
    const float* row = score.ptr<float>(y);
    float* brow = best.data() + static_cast<std::size_t>(by * cols);
    cv::Point* arow = best_at.data() + static_cast<std::size_t>(by * cols);
    for (int x = hm; x < hs.width - hm; ++x) {
      const int b = bucket_of_col[static_cast<std::size_t>(x)];
      if (row[x] > brow[b]) {
        brow[b] = row[x];
        arow[b] = cv::Point(x, y);
      }
    }
  }
  std::vector<cv::Point2f> out;
  for (std::size_t b = 0; b < count.size(); ++b) {
    if (count[b] >= config.features_per_bucket || best_at[b].x < 0 || best[b] < threshold) continue;
    const cv::Point2f p(static_cast<float>((best_at[b].x + 0.5) * sx - 0.5),
                        static_cast<float>((best_at[b].y + 0.5) * sy - 0.5));
    const std::size_t o =
        static_cast<std::size_t>((static_cast<int>(p.y) / cell) * ocols + static_cast<int>(p.x) / cell);
    if (occupied[o]) continue;
    out.push_back(p);
  }
  return out;
}

namespace {

/// Integer SAD search of the left patch at (u, v) along row v of the right image; the sub-pixel
/// disparity or a negative value.
float sad_disparity(const cv::Mat& left, const cv::Mat& right, int u, int v, const EgomotionConfig& c,
                    std::vector<std::uint16_t>& cost) {
  const int r = c.stereo_patch_radius;
  const int dmax = std::min(c.max_disparity_px, u - r);  // right patch stays inside the image
  if (dmax < 1) return -1.f;
  // cost[k] is the SAD at disparity d = dmax - k, so the inner loop runs forward in memory and
  // vectorises; (2r+1)^2 * 255 < 65536 for r <= 7.
  cost.assign(static_cast<std::size_t>(dmax + 1), 0);
  std::uint16_t* cst = cost.data();
  const int n = dmax + 1;
  for (int dy = -r; dy <= r; ++dy) {
    const std::uint8_t* lrow = left.ptr<std::uint8_t>(v + dy);
    const std::uint8_t* rrow = right.ptr<std::uint8_t>(v + dy);
    for (int dx = -r; dx <= r; ++dx) {
      const int lval = lrow[u + dx];
      const std::uint8_t* rp = rrow + (u + dx - dmax);
      for (int k = 0; k < n; ++k) {
        cst[k] = static_cast<std::uint16_t>(cst[k] + std::abs(lval - static_cast<int>(rp[k])));
      }
    }
  }
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (cost[static_cast<std::size_t>(k)] < cost[static_cast<std::size_t>(best)]) best = k;
  int second = std::numeric_limits<int>::max();
  for (int k = 0; k < n; ++k)
    if (std::abs(k - best) > 1)
      second = std::min(second, static_cast<int>(cost[static_cast<std::size_t>(k)]));
  const int bc = cost[static_cast<std::size_t>(best)];
  if (second != std::numeric_limits<int>::max() && bc >= c.stereo_uniqueness * second) return -1.f;
  if (best == 0 || best == n - 1) return -1.f;  // at the end of the range: no parabola, likely wrong
  const double c0 = cost[static_cast<std::size_t>(best - 1)], c2 = cost[static_cast<std::size_t>(best + 1)];
  const double den = c0 - 2.0 * bc + c2;
  const double off = den > 0 ? 0.5 * (c0 - c2) / den : 0.0;  // in k, i.e. towards smaller disparity
  return static_cast<float>(dmax - (best + off));
}

}  // namespace

std::vector<float> match_stereo(const std::vector<cv::Mat>& left_pyramid, const cv::Mat& left,
                                const cv::Mat& right, const std::vector<cv::Point2f>& points,
                                const EgomotionConfig& config, Workspace& ws) {
  std::vector<float> ur(points.size(), -1.f);
  if (points.empty()) return ur;
  const int r = config.stereo_patch_radius;
  std::vector<std::uint16_t>& cost = ws.cost;
  std::vector<cv::Point2f> lefts, rights;
  std::vector<std::size_t> which;
  lefts.reserve(points.size());
  rights.reserve(points.size());
  which.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int u = static_cast<int>(std::lround(points[i].x));
    const int v = static_cast<int>(std::lround(points[i].y));
    if (u < r || v < r || u >= left.cols - r || v >= left.rows - r) continue;
    const float d = sad_disparity(left, right, u, v, config, cost);
    if (d < 0) continue;
    lefts.push_back(points[i]);
    // The SAD ran at the rounded column; the disparity holds for the exact one to first order.
    rights.emplace_back(points[i].x - d, points[i].y);
    which.push_back(i);
  }
  if (lefts.empty()) return ur;
  // KLT refinement from the exact left position: sub-pixel accuracy the integer search lacks.
  std::vector<cv::Point2f> refined = rights;
  std::vector<std::uint8_t> status;
  std::vector<float> err;
  const cv::Size win(11, 11);
  cv::buildOpticalFlowPyramid(right, ws.right_pyramid, win, 0, /*withDerivatives=*/false,
                              cv::BORDER_REFLECT_101, cv::BORDER_CONSTANT, /*tryReuseInputImage=*/false);
  cv::calcOpticalFlowPyrLK(left_pyramid, ws.right_pyramid, lefts, refined, status, err, win, 0,
                           cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 10, 0.01),
                           cv::OPTFLOW_USE_INITIAL_FLOW);
  for (std::size_t j = 0; j < lefts.size(); ++j) {
    if (!status[j]) continue;
    if (std::abs(refined[j].y - lefts[j].y) > 0.75f) continue;  // rectified: same row
    if (std::abs(refined[j].x - rights[j].x) > 1.0f) continue;  // KLT ran off the SAD minimum
    const float disparity = lefts[j].x - refined[j].x;
    if (disparity < config.min_disparity_px) continue;
    ur[which[j]] = refined[j].x;
  }
  return ur;
}

}  // namespace sov::egomotion::detail
