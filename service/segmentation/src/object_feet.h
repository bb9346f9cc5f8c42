#pragma once
// The feet of the obstacles: a standing object's lowest points are within the ground band (the
// paper's 15 cm), so they were labelled ground, and its box stopped 15 cm above the ground. Below
// an obstacle's lowest pixel in a column, the pixels whose disparity stays that of the object's
// (a vertical face) are the object's foot; the ground's disparity grows by the plane's slope every
// row, so the walk stops within a few rows where the object does not reach the ground.

#include <vector>

#include <opencv2/core.hpp>

#include "sov/scene/scene_frame.h"

namespace sov::segmentation {

/// Relabels ground pixels of `labels` (CV_16U) below each column's obstacle pixels (ids of
/// `objects` of class obstacle or wall) to the object's id while the disparity (CV_32F, same size)
/// stays within tolerance_px of the obstacle's lowest pixel; extends those objects' bboxes down to
/// the pixels it relabelled.
void extend_obstacle_feet(cv::Mat& labels, const cv::Mat& disparity, std::vector<scene::SceneObject>& objects,
                          float tolerance_px = 0.4f);

}  // namespace sov::segmentation
