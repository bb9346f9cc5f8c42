#pragma once
// Grid SLIC superpixels (Achanta et al. 2012) on a downscaled image: each pixel is compared only
// with the cluster centres of the 3x3 grid cells around its own, so one iteration costs 9 distance
// evaluations a pixel. The distance adds disparity to grey level and position, so depth edges
// (a person in front of a wall of the same grey) separate superpixels too.

#include <vector>

#include <opencv2/core.hpp>

namespace sov::fusion {

struct SuperpixelParams {
  int max_superpixels = 500;
  int max_width = 320;
  int iterations = 4;
  float compactness = 12;         ///< grey levels equivalent to one grid step
  float disparity_weight = 4.0f;  ///< grey levels per pixel of disparity
};

class GridSlic {
 public:
  /// Segments grey (CV_8UC1) with its disparity (CV_32FC1, <= 0 none, same size). Reuses buffers.
  void segment(const cv::Mat& grey, const cv::Mat& disparity, const SuperpixelParams& params);

  int count() const { return static_cast<int>(centres_.size()); }
  /// CV_32S labels 0..count()-1 at the downscaled size: full-resolution pixel (u, v) has the label
  /// at (v / scale(), u / scale()).
  const cv::Mat& small_labels() const { return labels_; }
  int scale() const { return scale_; }

 private:
  struct Centre {
    float x, y, grey, disp;
  };
  struct Sum {
    double x, y, grey, disp;
    int n;
  };
  int scale_ = 1;
  int grid_x_ = 0, grid_y_ = 0;
  float step_ = 1;
  cv::Mat small_grey_, small_disp_, labels_, grey_f_, disp_f_;
  std::vector<int> cell_of_x_;
  std::vector<Centre> centres_;
  std::vector<Sum> sums_;
};

}  // namespace sov::fusion
