#pragma once
// The U-disparity regions of the obstacle points (the paper's section 3.3): a column histogram of
// the points' disparities (column / columns_per_bin x disparity / disparity_bin_px), cells under
// min_cell_points empty, dilation then erosion, connected components. Columns and disparities are
// those of the level heading view (the camera turned to the heading frame: lateral / forward,
// f b / forward), so a vertical pole is one column whatever the head's pitch and roll. Cells whose
// points all hang above head_height_lower_m (signs, branches) with the background farther under
// them in the image form a layer of their own, so a hanging object never joins the pole or wall it hangs
// from. A hanging cell next to a standing cell of its depth that reaches up to its top is the
// standing object's: in the neighbouring column, or within 12 px when the cell is sparse (the halo
// that stereo fattening leaves beside a trunk against a far background; a branch is a surface seen
// whole and stays hanging). A cell with only such points but something as near right under it in
// the image (its lower part hidden) is the standing layer's when it is held up so, by a standing
// cell or by a hidden cell held up beside it (a wall's or a cabinet's upper part seen over a box
// before it), or when it mostly moves (a person behind a crate); else it hangs (a sign's end seen
// over the crate just behind or under it).

#include <cstdint>
#include <vector>

#include "context.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// Obstacle points of a frame: not ground, inside the VOI, min_height_m < height <= voi.up_m.
std::vector<std::uint8_t> select_obstacle_points(const FrameContext& ctx, const ObstacleConfig& config,
                                                 const SceneVolume& voi);

struct UDisparityRegions {
  std::vector<int> point_region;  ///< per point: region 0..count-1, -1 none
  /// per region: 1 when from the hanging layer, or from the standing one with no point below
  /// head_height_lower_m and no cell held up by a standing cell beside it (what is under it is
  /// hidden by something nearer: the end of a sign seen over a bin before it)
  std::vector<std::uint8_t> region_hanging;
  std::vector<std::uint8_t> region_wall;  ///< per region: 1 for a wall plane (wall_planes.h)
  /// per region, after merge_close_regions: how many regions it was merged from (1: none merged)
  std::vector<int> region_parts;
  int count = 0;
};

/// The regions of the selected points (`selected` per point of ctx.points, 1 = an obstacle point).
/// Scratch images are kept between frames.
class UDisparity {
 public:
  UDisparityRegions segment(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                            const ObstacleConfig& config);

 private:
  std::vector<int> cell_;  ///< per point: cell index, -1 none
  /// Is a standing cell of about the same depth (disparity row) as (row, col), at most col_reach
  /// columns from it, as high as min_top_m (its highest point above the ground)?
  bool supported(int row, int col, float min_top_m, int r0, double bin_px, double fb, int rows, int cols,
                 int col_reach, const int* standing) const;

  std::vector<int> lowest_;       ///< per cell: its lowest point, -1 none
  std::vector<float> top_;        ///< per cell: its highest point's height, -1 none
  std::vector<int> v_lo_, v_hi_;  ///< per cell: its points' highest and lowest image row
  std::vector<int> moving_;       ///< per cell: its dynamic points
  cv::Mat count_, standing_, occupied_, labels_;
};

}  // namespace sov::segmentation
