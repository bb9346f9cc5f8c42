#include "superpixels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace sov::fusion {

void GridSlic::segment(const cv::Mat& grey, const cv::Mat& disparity, const SuperpixelParams& params) {
  scale_ = std::max(1, (grey.cols + params.max_width - 1) / std::max(1, params.max_width));
  const cv::Size small((grey.cols + scale_ - 1) / scale_, (grey.rows + scale_ - 1) / scale_);
  if (scale_ == 1) {
    grey.copyTo(small_grey_);
    disparity.copyTo(small_disp_);
  } else {
    cv::resize(grey, small_grey_, small, 0, 0, cv::INTER_AREA);
    cv::resize(disparity, small_disp_, small, 0, 0, cv::INTER_NEAREST);
  }
  const int w = small_grey_.cols, h = small_grey_.rows;
  labels_.create(h, w, CV_32SC1);

  // Grid step so that the grid has at most max_superpixels cells.
  const int k = std::max(1, params.max_superpixels);
  step_ = std::sqrt(static_cast<float>(w) * static_cast<float>(h) / static_cast<float>(k));
  grid_x_ = std::max(1, static_cast<int>(std::ceil(static_cast<float>(w) / step_)));
  grid_y_ = std::max(1, static_cast<int>(std::ceil(static_cast<float>(h) / step_)));
  while (grid_x_ * grid_y_ > k) {
    step_ *= 1.02f;
    grid_x_ = std::max(1, static_cast<int>(std::ceil(static_cast<float>(w) / step_)));
    grid_y_ = std::max(1, static_cast<int>(std::ceil(static_cast<float>(h) / step_)));
  }
  const float cell_w = static_cast<float>(w) / static_cast<float>(grid_x_);
  const float cell_h = static_cast<float>(h) / static_cast<float>(grid_y_);
  centres_.resize(static_cast<std::size_t>(grid_x_ * grid_y_));
  sums_.resize(centres_.size());
  auto disp_at = [&](int x, int y) {
    const float d = small_disp_.at<float>(y, x);
    return d > 0 ? d : 0.0f;
  };
  for (int gy = 0; gy < grid_y_; ++gy) {
    for (int gx = 0; gx < grid_x_; ++gx) {
      const int x = std::min(w - 1, static_cast<int>((static_cast<float>(gx) + 0.5f) * cell_w));
      const int y = std::min(h - 1, static_cast<int>((static_cast<float>(gy) + 0.5f) * cell_h));
      centres_[static_cast<std::size_t>(gy * grid_x_ + gx)] =
          Centre{static_cast<float>(x), static_cast<float>(y), static_cast<float>(small_grey_.at<std::uint8_t>(y, x)),
                 disp_at(x, y)};
    }
  }
  const float spatial = (params.compactness * params.compactness) / (step_ * step_);
  const float dw2 = params.disparity_weight * params.disparity_weight;
  for (int it = 0; it < std::max(1, params.iterations); ++it) {
    std::fill(sums_.begin(), sums_.end(), Sum{0, 0, 0, 0, 0});
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* grow = small_grey_.ptr<std::uint8_t>(y);
      const float* drow = small_disp_.ptr<float>(y);
      int* lrow = labels_.ptr<int>(y);
      const int gy = std::min(grid_y_ - 1, static_cast<int>(static_cast<float>(y) / cell_h));
      for (int x = 0; x < w; ++x) {
        const int gx = std::min(grid_x_ - 1, static_cast<int>(static_cast<float>(x) / cell_w));
        const float g = grow[x];
        const float d = drow[x] > 0 ? drow[x] : 0.0f;
        float best = std::numeric_limits<float>::max();
        int best_i = gy * grid_x_ + gx;
        for (int ny = std::max(0, gy - 1); ny <= std::min(grid_y_ - 1, gy + 1); ++ny) {
          for (int nx = std::max(0, gx - 1); nx <= std::min(grid_x_ - 1, gx + 1); ++nx) {
            const int ci = ny * grid_x_ + nx;
            const Centre& c = centres_[static_cast<std::size_t>(ci)];
            const float dg = g - c.grey, dd = d - c.disp, dx = static_cast<float>(x) - c.x,
                        dy = static_cast<float>(y) - c.y;
            const float dist = dg * dg + dw2 * dd * dd + spatial * (dx * dx + dy * dy);
            if (dist < best) {
              best = dist;
              best_i = ci;
            }
          }
        }
        lrow[x] = best_i;
        Sum& s = sums_[static_cast<std::size_t>(best_i)];
        s.x += x;
        s.y += y;
        s.grey += g;
        s.disp += d;
        s.n += 1;
      }
    }
    for (std::size_t i = 0; i < centres_.size(); ++i) {
      const Sum& s = sums_[i];
      if (s.n <= 0) continue;  // an empty cluster keeps its centre
      centres_[i] = Centre{static_cast<float>(s.x / s.n), static_cast<float>(s.y / s.n),
                           static_cast<float>(s.grey / s.n), static_cast<float>(s.disp / s.n)};
    }
  }
}

}  // namespace sov::fusion
