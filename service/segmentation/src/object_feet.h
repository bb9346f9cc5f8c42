#pragma once
// The feet of the obstacles: a standing object's lowest points are within the ground band (the
// paper's 15 cm), so they were labelled ground, and its box stopped 15 cm above the ground. A
// standing object's face is vertical: down an image column its disparity stays that of its lowest
// labelled pixels, down to the row where the ground plane's disparity reaches it, the face's
// contact line with the ground. The pixels between are the object's foot, when its disparity there
// mostly is the face's (GroundConfig::feet_*): where the object does not reach the ground (a
// gap under it), the ground behind it is seen there, with the plane's smaller disparity.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "context.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// What a column carries down the rows in extend_obstacle_feet (small: it is read at every pixel
/// of a busy row). Its mode is apart, in an array of its own: the busy-row test reads every column's.
struct FeetColumn {
  std::uint16_t id = 0;
  float face_disp = 0;  ///< the face's disparity in a foot
  float contact_v = 0;  ///< ... and the row of its contact with the ground (pixel centre convention)
  int start = 0, valid = 0, support = 0;
};

/// A foot found in a column: rows [v0, v1) of object `k`.
struct FootSpan {
  int u, v0, v1;
  std::size_t k;
};

/// A column's last face disparity asked for in extend_obstacle_feet: of object `id` at row `v`.
struct FaceMemo {
  int v = -1;
  std::uint16_t id = 0;
  float d = 0;
};

/// \brief extend_obstacle_feet's tables, kept from frame to frame by the stage: the label -> object
/// table (65536 entries, 256 kB) and the columns' states then reuse the last frame's pages, not new
/// memory that page-faults at its first touch. Only their memory is kept: the label table is all -1
/// between calls (a call resets the entries it set), the rest is rewritten by every call.
struct ObstacleFeetBuffers {
  std::vector<std::int32_t> standing;
  std::vector<float> up_col;
  std::vector<FeetColumn> columns;
  std::vector<std::uint16_t> modes;
  std::vector<FaceMemo> face_memo;
  std::vector<int> stripe_lowest, lowest;
  std::vector<std::vector<FootSpan>> stripe_feet;  ///< each stripe's feet
};

/// Sizes `buffers` for images `width` columns wide and writes them once (their pages are then
/// mapped before the first frame).
void touch_feet_buffers(ObstacleFeetBuffers& buffers, int width);

/// Relabels the ground and unlabelled pixels of `labels` (CV_16U) below each column's lowest
/// pixels of a standing object (an id of `objects` of class obstacle or wall, not head-height)
/// down to the row where `ground`'s disparity reaches the object's (the median of its last
/// feet_face_rows disparities in the column, CV_32F `disparity` of labels' size), when the face
/// there is at most feet_max_height_m above the ground and at least feet_min_share of the
/// pixels with a disparity lie within feet_tolerance_px of the face's; extends those objects'
/// bboxes down to the pixels it relabelled. Without a ground, nothing. `buffers`: kept memory for
/// the pass (none: its own).
void extend_obstacle_feet(cv::Mat& labels, const cv::Mat& disparity,
                          const pipeline::RectifiedGeometry& geometry,
                          const std::optional<GroundModel>& ground, const GroundConfig& config,
                          std::vector<scene::SceneObject>& objects, ObstacleFeetBuffers* buffers = nullptr);

}  // namespace sov::segmentation
