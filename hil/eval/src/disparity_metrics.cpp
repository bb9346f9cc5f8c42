#include "sov/eval/disparity_metrics.h"

#include <algorithm>
#include <cmath>

namespace sov::eval {

cv::Mat interpolate_background(const cv::Mat& disparity) {
  CV_Assert(disparity.type() == CV_32FC1);
  cv::Mat d = disparity.clone();
  const int w = d.cols, h = d.rows;
  auto valid = [](float v) { return v > 0.0f; };
  for (int v = 0; v < h; ++v) {
    float* row = d.ptr<float>(v);
    int count = 0;
    for (int u = 0; u < w; ++u) {
      if (valid(row[u])) {
        if (count >= 1) {
          const int u1 = u - count, u2 = u - 1;
          if (u1 > 0 && u2 < w - 1) {
            const float fill = std::min(row[u1 - 1], row[u2 + 1]);
            for (int k = u1; k <= u2; ++k) row[k] = fill;
          }
        }
        count = 0;
      } else {
        ++count;
      }
    }
    for (int u = 0; u < w; ++u) {
      if (valid(row[u])) {
        for (int k = 0; k < u; ++k) row[k] = row[u];
        break;
      }
    }
    for (int u = w - 1; u >= 0; --u) {
      if (valid(row[u])) {
        for (int k = u + 1; k < w; ++k) row[k] = row[u];
        break;
      }
    }
  }
  for (int u = 0; u < w; ++u) {
    for (int v = 0; v < h; ++v) {
      if (valid(d.at<float>(v, u))) {
        for (int k = 0; k < v; ++k) d.at<float>(k, u) = d.at<float>(v, u);
        break;
      }
    }
    for (int v = h - 1; v >= 0; --v) {
      if (valid(d.at<float>(v, u))) {
        for (int k = v + 1; k < h; ++k) d.at<float>(k, u) = d.at<float>(v, u);
        break;
      }
    }
  }
  return d;
}

DisparityScore score_disparity(const cv::Mat& gt, const cv::Mat& estimate) {
  CV_Assert(gt.type() == CV_32FC1 && estimate.type() == CV_32FC1 && gt.size() == estimate.size());
  const cv::Mat filled = interpolate_background(estimate);
  DisparityScore s;
  double abs_sum = 0;
  for (int v = 0; v < gt.rows; ++v) {
    const float* g = gt.ptr<float>(v);
    const float* e = estimate.ptr<float>(v);
    const float* f = filled.ptr<float>(v);
    for (int u = 0; u < gt.cols; ++u) {
      if (!(g[u] > 0.0f)) continue;
      ++s.gt_pixels;
      if (e[u] > 0.0f) ++s.est_pixels;
      // A map with no valid pixel at all stays unfilled; it scores as maximally wrong (0 disparity).
      const float est = f[u] > 0.0f ? f[u] : 0.0f;
      const float err = std::fabs(g[u] - est);
      abs_sum += err;
      if (err > 3.0f && err / std::fabs(g[u]) > 0.05f) ++s.bad_pixels;
    }
  }
  s.mean_abs_error = s.gt_pixels ? abs_sum / static_cast<double>(s.gt_pixels) : 0.0;
  return s;
}

cv::Mat decode_disparity_u16(const cv::Mat& u16) {
  CV_Assert(u16.type() == CV_16UC1);
  cv::Mat out;
  u16.convertTo(out, CV_32F, 1.0 / 256.0);
  return out;
}

}  // namespace sov::eval
