#pragma once
// Internal: bucketed corner detection and row-constrained sub-pixel stereo matching.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "sov/egomotion/egomotion_stage.h"

namespace sov::egomotion::detail {

/// Buffers kept from frame to frame: fresh multi-megabyte allocations cost a page fault a page
/// on first touch, which on the target VM dominated detection (measured 12.8 ms against 2 ms).
struct Workspace {
  cv::Mat gxx, gyy, gxy, score;        ///< structure tensor and Shi-Tomasi score, half resolution
  std::vector<cv::Mat> right_pyramid;  ///< the right image with the KLT border, level 0 only
  std::vector<std::uint16_t> cost;     ///< SAD costs of one search
};

/// New corners of an image of size `grey` (Shi-Tomasi score from `half_deriv`, its Scharr
/// derivatives at half resolution, CV_16SC2 as buildOpticalFlowPyramid makes them): the best one of
/// each bucket holding fewer than config.features_per_bucket `existing` points, if it scores above
/// the thresholds, is not within min_feature_distance_px of an existing point and not closer to the
/// border than `margin_px`.
std::vector<cv::Point2f> detect_bucketed(cv::Size grey, const cv::Mat& half_deriv,
                                         const std::vector<cv::Point2f>& existing,
                                         const EgomotionConfig& config, int margin_px, Workspace& ws);

/// For each left point, the sub-pixel right-image column on the same row, or a negative value
/// where no unique match was found (integer SAD search over 0..max disparity with a parabola
/// fit, then KLT refinement from the exact sub-pixel left position). `left_pyramid` is the
/// buildOpticalFlowPyramid output of the left image (derivatives included).
std::vector<float> match_stereo(const std::vector<cv::Mat>& left_pyramid, const cv::Mat& left,
                                const cv::Mat& right, const std::vector<cv::Point2f>& points,
                                const EgomotionConfig& config, Workspace& ws);

}  // namespace sov::egomotion::detail
