#pragma once
// The feet of the obstacles: a standing object's lowest points are within the ground band (the
// paper's 15 cm), so they were labelled ground, and its box stopped 15 cm above the ground. A
// standing object's face is vertical: down an image column its disparity stays that of its lowest
// labelled pixels, down to the row where the ground plane's disparity reaches it, the face's
// contact line with the ground. The pixels between are the object's foot, when its disparity there
// mostly is the face's (GroundConfig::feet_*): where the object does not reach the ground (a
// gap under it), the ground behind it is seen there, with the plane's smaller disparity.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "context.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// Relabels the ground and unlabelled pixels of `labels` (CV_16U) below each column's lowest
/// pixels of a standing object (an id of `objects` of class obstacle or wall, not head-height)
/// down to the row where `ground`'s disparity reaches the object's (the median of its last
/// feet_face_rows disparities in the column, CV_32F `disparity` of labels' size), when the face
/// there is at most feet_max_height_m above the ground and at least feet_min_share of the
/// pixels with a disparity lie within feet_tolerance_px of the face's; extends those objects'
/// bboxes down to the pixels it relabelled. Without a ground, nothing.
void extend_obstacle_feet(cv::Mat& labels, const cv::Mat& disparity,
                          const pipeline::RectifiedGeometry& geometry,
                          const std::optional<GroundModel>& ground, const GroundConfig& config,
                          std::vector<scene::SceneObject>& objects);

}  // namespace sov::segmentation
