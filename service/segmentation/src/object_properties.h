#pragma once
// A scene object from its points: image box, camera-frame box (robust percentiles), distance,
// azimuth, and the classes wall (a near-vertical plane, wide, tall and flat, or narrower where the
// image's side or the VOI's boundary cuts it), head height (the
// lower edge above head_height_lower_m) and dynamic.

#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "context.h"
#include "sov/scene/scene_frame.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// The object of the points `members` (indices into ctx.points), id 0. `scratch` is reused.
/// `voi`: the volume the points were selected in (a wall it cuts is a wall though narrow; none:
/// only the image's sides cut).
scene::SceneObject object_from_points(const FrameContext& ctx, const std::vector<int>& members,
                                      const ObstacleConfig& config, std::vector<float>& scratch,
                                      const SceneVolume* voi = nullptr);

/// The share of the robust image box of the points `members` that their blocks (the fused
/// model's 2x2 block each) cover: a surface seen whole fills its box, a sparse halo does not.
double image_fill(const FrameContext& ctx, const std::vector<int>& members, const ObstacleConfig& config,
                  std::vector<float>& scratch);
/// The same share for `points` points in the image box `bbox` (u0, v0, u1, v1).
double fill_of_box(const std::array<double, 4>& bbox, std::size_t points);

/// Keeps of the points `members` of a hanging region the image rows (the fused model's 2 px block
/// rows) that it fills: its first and last rows go while their points cover less than
/// head_height_min_fill of the region's robust image width (each row over head_height_fill_rows
/// block rows); a gap inside stays (a nearer branch hiding a band of a sign). A branch or a sign
/// is a surface seen whole, a few rows tall; stereo leaves a sparse halo at its depth under and
/// over it where the background is far (the sky, beside the trunk it grows from), which would make
/// its box several times as tall as it is and its fill drop it. Unchanged when no row fills that
/// much (the object's own fill test decides then).
void keep_dense_rows(const FrameContext& ctx, std::vector<int>& members, const ObstacleConfig& config,
                     std::vector<float>& scratch);

/// Narrows the image box of `object` (the object of the points `members`) to the 2 px columns
/// from the first to the last that hold at least box_min_column_share of the points of its
/// box_column_reference-quantile column: the sparse halo that stereo fattening leaves beside a
/// pole at its depth goes. The camera-frame box stays (the points' percentiles).
void trim_sparse_columns(const FrameContext& ctx, const std::vector<int>& members,
                         const ObstacleConfig& config, scene::SceneObject& object);

/// The camera-frame box of an object (centre +- size / 2).
struct ObjectBox {
  Eigen::Vector3f lo, hi;
};
ObjectBox box_of(const scene::SceneObject& object);

}  // namespace sov::segmentation
