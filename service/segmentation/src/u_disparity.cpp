#include "u_disparity.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

namespace sov::segmentation {
namespace {

constexpr double kMinDepthM = 0.25;         // nearer points fall in the last disparity bin
constexpr double kFartherDisparity = 0.85;  // the background is this much farther (disparity ratio)
constexpr double kSupportDepthM = 0.3;      // standing points this near in depth can hold a cell up
// ... when they reach this near under its highest point: the trunk beside its side seen only high
// up reaches as high as that side; a crate under a sign reaches only to under the sign's lower edge
// (cluttered dev seed 31: a sign whose lowest points were 0.1 m over the crates under it went to the
// crates' region in 3 frames).
constexpr float kSupportGapM = 0.10f;
// ... and stand in a neighbouring column; a sparse cell (its points fill less than
// head_height_min_fill of its column's pixels between its highest and lowest point) also when
// they stand this near in the image's columns: stereo fattening leaves a halo of points at a
// trunk's depth some pixels beside it, hanging where the background behind is far, while a sign
// or a branch hanging from the trunk is a surface seen whole.
constexpr int kHaloColumnsPx = 12;
constexpr double kBlockPixels = 4.0;  // a point of the fused model stands for a 2x2 block

/// Dilation then erosion of a CV_8U occupancy, in place.
void close_occupancy(cv::Mat& occupancy, int dilate, int erode) {
  if (dilate > 1)
    cv::dilate(occupancy, occupancy, cv::getStructuringElement(cv::MORPH_RECT, {dilate, dilate}));
  if (erode > 1) cv::erode(occupancy, occupancy, cv::getStructuringElement(cv::MORPH_RECT, {erode, erode}));
}

/// Does the disparity map show something clearly farther than `p` (or nothing) just under its
/// pixel? Then p is the lower edge of something hanging in front of the background. A surface as
/// near or nearer under it (a wall seen on below its top, a box in front) hides what is under p.
bool free_below(const FrameContext& ctx, const fusion::SegmentationPoint& p) {
  if (ctx.disparity == nullptr || ctx.disparity->empty() || !(p.p_cam.z() > 0)) return true;
  const cv::Mat& disp = *ctx.disparity;
  const double d = ctx.geometry.f_px * ctx.geometry.baseline_m / p.p_cam.z();
  const int u = std::clamp(p.pixel.x, 0, disp.cols - 1);
  for (int dv : {4, 8, 12, 16, 24}) {  // past the foreground fattening at the edge
    const int v = p.pixel.y + dv;
    if (v >= disp.rows) return false;
    const float below = disp.at<float>(v, u);
    if (!(below > 0) || below < kFartherDisparity * d) return true;
  }
  return false;
}

}  // namespace

bool UDisparity::supported(int row, int col, float min_top_m, int r0, double bin_px, double fb, int rows,
                           int cols, int col_reach, const int* standing) const {
  // Disparity d = fb / z moves by d^2 dz / fb for a depth change dz.
  const double d = (row + r0 + 0.5) * bin_px;
  const int reach = static_cast<int>(std::ceil(d * d * kSupportDepthM / fb / bin_px));
  for (int r = std::max(0, row - reach); r <= std::min(rows - 1, row + reach); ++r) {
    for (int c = std::max(0, col - col_reach); c <= std::min(cols - 1, col + col_reach); ++c) {
      const int k = r * cols + c;
      if (standing[k] > 0 && top_[static_cast<std::size_t>(k)] >= min_top_m) return true;
    }
  }
  return false;
}

std::vector<std::uint8_t> select_obstacle_points(const FrameContext& ctx, const ObstacleConfig& config,
                                                 const SceneVolume& voi) {
  const std::size_t n = ctx.points != nullptr ? ctx.points->size() : 0;
  std::vector<std::uint8_t> selected(n, 0);
  const bool have_height = ctx.ground.has_value() && ctx.height.size() == n;
  for (std::size_t i = 0; i < n; ++i) {
    if ((i < ctx.is_ground.size() && ctx.is_ground[i] != 0) ||
        (i < ctx.in_voi.size() && ctx.in_voi[i] == 0)) {
      continue;
    }
    if (have_height && !(ctx.height[i] > config.min_height_m && ctx.height[i] <= voi.up_m)) continue;
    selected[i] = 1;
  }
  return selected;
}

UDisparityRegions UDisparity::segment(const FrameContext& ctx, const std::vector<std::uint8_t>& selected,
                                      const ObstacleConfig& config) {
  const auto& pts = *ctx.points;
  const std::size_t n = pts.size();
  UDisparityRegions out;
  out.point_region.assign(n, -1);
  const double f = ctx.geometry.f_px, fb = f * ctx.geometry.baseline_m;
  const int cpb = std::max(1, config.columns_per_bin);
  const double bin_px = config.disparity_bin_px > 0 ? config.disparity_bin_px : 1.0;
  const int width = ctx.geometry.size.width;
  // Columns of the level heading view: its field of view is the camera's, turned by the pitch and
  // roll, so it reaches a little beyond the image on both sides.
  const int margin = width / 4;
  const int cols = (width + 2 * margin + cpb - 1) / cpb;
  const int all_rows = static_cast<int>(std::ceil(fb / kMinDepthM / bin_px)) + 1;
  if (width <= 0 || !(fb > 0)) return out;
  const bool have_height = ctx.height.size() == n;
  Eigen::Vector3f right = Eigen::Vector3f::UnitX(), forward = Eigen::Vector3f::UnitZ();
  if (ctx.ground) {
    right = ctx.ground->right.cast<float>();
    forward = ctx.ground->forward.cast<float>();
  }
  const double cx = ctx.geometry.cx + margin;
  // The cells of the points, then only the band of disparity rows they use (the VOI's depths).
  cell_.assign(n, -1);
  int r_min = all_rows, r_max = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (selected[i] == 0) continue;
    const float z = forward.dot(pts[i].p_cam);
    if (!(z > 0)) continue;
    const double u = cx + f * right.dot(pts[i].p_cam) / z;
    const int c = std::clamp(static_cast<int>(std::floor(u / cpb)), 0, cols - 1);
    const int r = std::min(static_cast<int>(fb / z / bin_px), all_rows - 1);
    cell_[i] = r * cols + c;
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  if (r_max < 0) return out;
  const int pad = std::max(config.dilate, config.erode) + 1;
  const int r0 = std::max(0, r_min - pad);
  const int rows = std::min(all_rows - 1, r_max + pad) - r0 + 1;
  count_.create(rows, cols, CV_32S);
  standing_.create(rows, cols, CV_32S);
  count_.setTo(0);
  standing_.setTo(0);
  const auto cells = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  lowest_.assign(cells, -1);
  top_.assign(cells, -1.0f);
  v_lo_.assign(cells, std::numeric_limits<int>::max());
  v_hi_.assign(cells, -1);
  moving_.assign(cells, 0);
  auto* count = count_.ptr<int>();
  auto* standing = standing_.ptr<int>();
  for (std::size_t i = 0; i < n; ++i) {
    if (cell_[i] < 0) continue;
    const int k = cell_[i] - r0 * cols;
    cell_[i] = k;
    ++count[k];
    moving_[static_cast<std::size_t>(k)] += pts[i].dynamic ? 1 : 0;
    if (!have_height || ctx.height[i] < config.head_height_lower_m) ++standing[k];
    v_lo_[static_cast<std::size_t>(k)] = std::min(v_lo_[static_cast<std::size_t>(k)], pts[i].pixel.y);
    v_hi_[static_cast<std::size_t>(k)] = std::max(v_hi_[static_cast<std::size_t>(k)], pts[i].pixel.y);
    float& top = top_[static_cast<std::size_t>(k)];
    top = std::max(top, have_height ? ctx.height[i] : 0.0f);
    int& low = lowest_[static_cast<std::size_t>(k)];
    if (have_height && (low < 0 || ctx.height[i] < ctx.height[static_cast<std::size_t>(low)])) {
      low = static_cast<int>(i);
    }
  }

  // Two layers: standing cells (any point below the head-height edge) and hanging cells, those
  // whose lowest point has the background farther right under it in the image (not a wall's
  // upper part seen over a box or at the image's edge) and no standing points of about the same
  // column and depth reaching up to it (the side of a trunk whose lower points fell in the
  // neighbouring disparity bin is the trunk's).
  const int min_cell = std::max(1, config.min_cell_points);
  std::vector<std::uint8_t> hanging(static_cast<std::size_t>(rows * cols), 0);
  std::vector<int> held_up(static_cast<std::size_t>(rows * cols), 0);  // by a standing cell
  std::vector<int> hidden;  // cells whose lowest point has something as near right under it
  for (int k = 0; k < rows * cols; ++k) {
    if (count[k] < min_cell || standing[k] != 0) continue;
    const int low = lowest_[static_cast<std::size_t>(k)];
    if (low < 0) continue;
    const bool free = free_below(ctx, pts[static_cast<std::size_t>(low)]);
    if (!free && !have_height) continue;
    const float min_top = top_[static_cast<std::size_t>(k)] - kSupportGapM;
    const auto kk = static_cast<std::size_t>(k);
    const double fill = kBlockPixels * count[k] / (cpb * (v_hi_[kk] - v_lo_[kk] + 2.0));
    const int reach = fill < config.head_height_min_fill ? std::max(1, kHaloColumnsPx / cpb) : 1;
    held_up[kk] = supported(k / cols, k % cols, min_top, r0, bin_px, fb, rows, cols, reach, standing) ? 1 : 0;
    hanging[kk] = free && held_up[kk] == 0 ? 1 : 0;
    // Nothing hangs in the air and moves (hanging_max_dynamic_share): a moving thing seen over what
    // hides its lower part (a person behind a crate) stands behind it, in the standing layer.
    const bool moves = moving_[kk] > config.hanging_max_dynamic_share * count[k];
    if (!free && held_up[kk] == 0 && !moves) hidden.push_back(k);
  }
  // A hidden cell (its lower part hidden by something as near under it in the image) is the
  // standing layer's when a held-up cell beside it reaches up to it, cell by cell (a wall's upper
  // part seen over a box before it, held up where the wall is seen down to the ground); else it
  // hangs: the end of a sign seen over the top of a crate or a bin under it, which the standing
  // layer would join to that crate.
  for (bool grew = true; grew;) {
    grew = false;
    for (int& k : hidden) {
      if (k < 0) continue;
      const auto kk = static_cast<std::size_t>(k);
      const float min_top = top_[kk] - kSupportGapM;
      if (!supported(k / cols, k % cols, min_top, r0, bin_px, fb, rows, cols, 1, held_up.data())) continue;
      held_up[kk] = 1;
      k = -1;
      grew = true;
    }
  }
  for (int k : hidden) {
    if (k >= 0) hanging[static_cast<std::size_t>(k)] = 1;
  }
  int offset = 0;
  out.region_hanging.clear();
  std::vector<int> layer_label[2];
  for (int layer = 0; layer < 2; ++layer) {
    occupied_.create(rows, cols, CV_8U);
    auto* occ = occupied_.ptr<std::uint8_t>();
    for (int k = 0; k < rows * cols; ++k) {
      occ[k] = count[k] >= min_cell && (hanging[static_cast<std::size_t>(k)] != 0) == (layer == 1) ? 255 : 0;
    }
    close_occupancy(occupied_, config.dilate, config.erode);
    const int labels = cv::connectedComponents(occupied_, labels_, 8, CV_32S) - 1;
    const int* lab = labels_.ptr<int>();
    layer_label[layer].assign(lab, lab + rows * cols);
    for (int& l : layer_label[layer]) l = l > 0 ? l - 1 + offset : -1;
    out.region_hanging.insert(out.region_hanging.end(), static_cast<std::size_t>(std::max(0, labels)),
                              static_cast<std::uint8_t>(layer));
    offset += std::max(0, labels);
  }
  out.count = offset;
  out.region_wall.assign(static_cast<std::size_t>(offset), 0);
  // A point takes the label of its cell in the layer of its cell.
  for (std::size_t i = 0; i < n; ++i) {
    const int k = cell_[i];
    if (k < 0) continue;
    const auto kk = static_cast<std::size_t>(k);
    out.point_region[i] = layer_label[hanging[kk] != 0 ? 1 : 0][kk];
  }
  // A region of the standing layer with no point below the head-height edge and no cell held up
  // by a standing one beside it hangs too: it is there only because something nearer hides what
  // is under it (a sign's end seen over a bin before it), the rest of a hanging object.
  if (have_height) {
    std::vector<std::uint8_t> stands(static_cast<std::size_t>(offset), 0);
    for (std::size_t i = 0; i < n; ++i) {
      const int r = out.point_region[i];
      if (r >= 0 &&
          (ctx.height[i] < config.head_height_lower_m || held_up[static_cast<std::size_t>(cell_[i])] != 0))
        stands[static_cast<std::size_t>(r)] = 1;
    }
    for (std::size_t r = 0; r < stands.size(); ++r) out.region_hanging[r] = stands[r] == 0 ? 1 : 0;
  }
  return out;
}

}  // namespace sov::segmentation
