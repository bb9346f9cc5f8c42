#include "sov/eval/fusion_metrics.h"

#include <cmath>

namespace sov::eval {

cv::Mat box_mask(const cv::Mat& gt_depth_m, double f_px, double cx, double cy, const CameraBox& box) {
  CV_Assert(gt_depth_m.type() == CV_32FC1);
  cv::Mat mask = cv::Mat::zeros(gt_depth_m.size(), CV_8UC1);
  const float inv_f = static_cast<float>(1.0 / f_px);
  for (int v = 0; v < gt_depth_m.rows; ++v) {
    const float* zrow = gt_depth_m.ptr<float>(v);
    std::uint8_t* mrow = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < gt_depth_m.cols; ++u) {
      const float z = zrow[u];
      if (!(z > 0)) continue;
      const float x = (static_cast<float>(u) - static_cast<float>(cx)) * z * inv_f;
      const float y = (static_cast<float>(v) - static_cast<float>(cy)) * z * inv_f;
      if (x >= box.x_min && x <= box.x_max && y >= box.y_min && y <= box.y_max && z >= box.z_min &&
          z <= box.z_max) {
        mrow[u] = 255;
      }
    }
  }
  return mask;
}

DepthDeviation depth_deviation(const cv::Mat& gt_depth_m, const cv::Mat& est_depth_m, const cv::Mat& mask) {
  CV_Assert(gt_depth_m.type() == CV_32FC1 && est_depth_m.type() == CV_32FC1 && mask.type() == CV_8UC1);
  CV_Assert(gt_depth_m.size() == est_depth_m.size() && gt_depth_m.size() == mask.size());
  DepthDeviation out;
  for (int v = 0; v < gt_depth_m.rows; ++v) {
    const float* g = gt_depth_m.ptr<float>(v);
    const float* e = est_depth_m.ptr<float>(v);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < gt_depth_m.cols; ++u) {
      if (m[u] == 0 || !(g[u] > 0)) continue;
      ++out.pixels;
      if (!(e[u] > 0)) continue;
      ++out.covered;
      out.sum_relative += std::abs(static_cast<double>(e[u]) - g[u]) / g[u];
    }
  }
  return out;
}

cv::Mat depth_from_disparity(const cv::Mat& disparity, double f_px, double baseline_m) {
  CV_Assert(disparity.type() == CV_32FC1);
  cv::Mat z = cv::Mat::zeros(disparity.size(), CV_32FC1);
  const float fb = static_cast<float>(f_px * baseline_m);
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    float* zr = z.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      if (d[u] > 0) zr[u] = fb / d[u];
    }
  }
  return z;
}

DynamicScore dynamic_score(const cv::Mat& truth, const cv::Mat& marked, const cv::Mat& mask) {
  CV_Assert(truth.type() == CV_8UC1 && marked.type() == CV_8UC1 && mask.type() == CV_8UC1);
  CV_Assert(truth.size() == marked.size() && truth.size() == mask.size());
  DynamicScore out;
  for (int v = 0; v < truth.rows; ++v) {
    const std::uint8_t* t = truth.ptr<std::uint8_t>(v);
    const std::uint8_t* k = marked.ptr<std::uint8_t>(v);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < truth.cols; ++u) {
      if (m[u] == 0) continue;
      if (t[u] != 0) {
        ++out.dynamic_pixels;
        if (k[u] != 0) ++out.dynamic_marked;
      } else {
        ++out.static_pixels;
        if (k[u] != 0) ++out.static_marked;
      }
    }
  }
  return out;
}

}  // namespace sov::eval
