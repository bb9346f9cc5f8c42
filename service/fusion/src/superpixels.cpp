#include "superpixels.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace sov::fusion {

namespace {
constexpr int kRun = 32;  ///< pixels assigned together (a grid cell's row is ~11 at 500 superpixels)
}  // namespace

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
          Centre{static_cast<float>(x), static_cast<float>(y),
                 static_cast<float>(small_grey_.at<std::uint8_t>(y, x)), disp_at(x, y)};
    }
  }
  const float spatial = (params.compactness * params.compactness) / (step_ * step_);
  const float dw2 = params.disparity_weight * params.disparity_weight;
  // Float copies of the inputs (disparity clamped at 0) and the grid cell of each row and column:
  // the assignment below then runs over runs of pixels that share their 3x3 candidate centres,
  // centre by centre, in loops over x that vectorize.
  small_grey_.convertTo(grey_f_, CV_32F);
  cv::max(small_disp_, 0.0f, disp_f_);
  cell_of_x_.resize(static_cast<std::size_t>(w) + 1);
  for (int x = 0; x < w; ++x) {
    cell_of_x_[static_cast<std::size_t>(x)] =
        std::min(grid_x_ - 1, static_cast<int>(static_cast<float>(x) / cell_w));
  }
  cell_of_x_[static_cast<std::size_t>(w)] = grid_x_;  // sentinel: ends the last run
  for (int it = 0; it < std::max(1, params.iterations); ++it) {
    std::fill(sums_.begin(), sums_.end(), Sum{0, 0, 0, 0, 0});
    for (int y = 0; y < h; ++y) {
      const float* grow = grey_f_.ptr<float>(y);
      const float* drow = disp_f_.ptr<float>(y);
      int* lrow = labels_.ptr<int>(y);
      const int gy = std::min(grid_y_ - 1, static_cast<int>(static_cast<float>(y) / cell_h));
      const float fy = static_cast<float>(y);
      int x0 = 0;
      while (x0 < w) {
        const int gx = cell_of_x_[static_cast<std::size_t>(x0)];
        int x1 = x0 + 1;
        while (x1 - x0 < kRun && cell_of_x_[static_cast<std::size_t>(x1)] == gx) ++x1;
        const int n = x1 - x0;
        // Local copies: the compiler sees that nothing aliases and vectorizes the loops over x.
        float g[kRun], d[kRun], xf[kRun], best[kRun];
        int lab[kRun];
        for (int i = 0; i < n; ++i) {
          g[i] = grow[x0 + i];
          d[i] = drow[x0 + i];
          xf[i] = static_cast<float>(x0 + i);
          best[i] = std::numeric_limits<float>::max();
          lab[i] = 0;
        }
        // Candidates in the order (ny, nx) ascending; a strict < keeps the first of equal ones.
        for (int ny = std::max(0, gy - 1); ny <= std::min(grid_y_ - 1, gy + 1); ++ny) {
          for (int nx = std::max(0, gx - 1); nx <= std::min(grid_x_ - 1, gx + 1); ++nx) {
            const int ci = ny * grid_x_ + nx;
            const Centre& c = centres_[static_cast<std::size_t>(ci)];
            const float dy = fy - c.y, cg = c.grey, cd = c.disp, cx = c.x;
            const float row_term = spatial * dy * dy;
            for (int i = 0; i < n; ++i) {
              const float dg = g[i] - cg, dd = d[i] - cd, dx = xf[i] - cx;
              const float dist = dg * dg + dw2 * dd * dd + spatial * dx * dx + row_term;
              const bool better = dist < best[i];
              best[i] = better ? dist : best[i];
              lab[i] = better ? ci : lab[i];
            }
          }
        }
        std::copy(lab, lab + n, lrow + x0);
        x0 = x1;
      }
      for (int x = 0; x < w; ++x) {
        Sum& sm = sums_[static_cast<std::size_t>(lrow[x])];
        sm.x += static_cast<float>(x);
        sm.y += fy;
        sm.grey += grow[x];
        sm.disp += drow[x];
        sm.n += 1;
      }
    }
    for (std::size_t i = 0; i < centres_.size(); ++i) {
      const Sum& sm = sums_[i];
      if (sm.n <= 0) continue;  // an empty cluster keeps its centre
      const float inv_n = 1.0f / static_cast<float>(sm.n);
      centres_[i] = Centre{static_cast<float>(sm.x) * inv_n, static_cast<float>(sm.y) * inv_n,
                           static_cast<float>(sm.grey) * inv_n, static_cast<float>(sm.disp) * inv_n};
    }
  }
}

}  // namespace sov::fusion
