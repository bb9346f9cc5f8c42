#pragma once
// The paper's deliberate under-segmentation: U-disparity regions whose 3-D boxes (in the heading
// frame: right, height above the ground, forward) are nearer than merge_gap_m + merge_gap_per_m * z
// in all three directions become one region, so a far cluster is one obstacle and separates as the
// wearer approaches. A hanging region never merges with a standing one, nor a wall with what is
// not one (a bin beside the wall stays an obstacle of its own).

#include <vector>

#include "context.h"
#include "u_disparity.h"

namespace sov::segmentation {

/// Merges the regions of `regions` in place: point_region then holds the merged indices
/// 0..count-1, region_hanging the merged regions' layer, region_parts how many regions each was
/// merged from.
void merge_close_regions(const FrameContext& ctx, const ObstacleConfig& config, UDisparityRegions& regions);

}  // namespace sov::segmentation
