#include "sov/segmentation/segmentation_stage.h"

#include <mutex>
#include <utility>

#include "free_space.h"
#include "ground_labels.h"
#include "ground_plane.h"
#include "negative_obstacles.h"
#include "object_feet.h"
#include "obstacles.h"
#include "parallel_chunks.h"
#include "sov/scene/labels.h"
#include "sov/segmentation/gravity.h"

namespace sov::segmentation {
namespace {

constexpr int kMinRowPairsPerChunk = 16;  // parallel_chunks.h

/// The current disparity as a segmentation set (cold start): every 2x2 block's top-left pixel
/// with a disparity, as the fused model would hold it at half resolution. Chunks of rows in
/// parallel: each counts its points, then writes them at its offset (chunk_offsets), in row
/// order, into `out` (which keeps its memory from frame to frame: no list of a chunk's own to
/// allocate and copy).
void points_from_disparity(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g,
                           std::vector<fusion::SegmentationPoint>& out) {
  const double fb = g.f_px * g.baseline_m, inv_f = 1.0 / g.f_px;
  const auto kept = [&](float d) { return d > 0 && !(fb / d < 0.3); };
  const Chunks chunks(disparity.rows / 2, kMinRowPairsPerChunk);
  const std::vector<std::size_t> offset = chunk_offsets(chunks, [&](int, int begin, int end) {
    std::size_t n = 0;
    for (int v = 2 * begin; v < 2 * end; v += 2) {
      const float* row = disparity.ptr<float>(v);
      for (int u = 0; u + 1 < disparity.cols; u += 2) n += kept(row[u]) ? 1 : 0;
    }
    return n;
  });
  if (out.capacity() < offset.back()) {
    // Grown with room to spare, and without copying the old points (all rewritten below): the next
    // cold frames, a little larger, then fit.
    out.clear();
    out.reserve(offset.back() + offset.back() / 4);
  }
  out.resize(offset.back());
  parallel_chunks(chunks, [&](int chunk, int begin, int end) {
    std::size_t k = offset[static_cast<std::size_t>(chunk)];
    for (int v = 2 * begin; v < 2 * end; v += 2) {
      const float* row = disparity.ptr<float>(v);
      for (int u = 0; u + 1 < disparity.cols; u += 2) {
        const float d = row[u];
        if (!kept(d)) continue;
        const double z = fb / d;
        fusion::SegmentationPoint p;
        p.p_cam = Eigen::Vector3f(static_cast<float>((u + 1.0 - g.cx) * inv_f * z),
                                  static_cast<float>((v + 1.0 - g.cy) * inv_f * z), static_cast<float>(z));
        p.confidence = 1;
        p.pixel = {u + 1, v + 1};
        out[k++] = p;
      }
    }
  });
}

}  // namespace

struct SegmentationStage::Impl {
  Impl(const SegmentationConfig& c, const std::optional<cv::Matx44d>& T, const cv::Size& image_size)
      : config(c),
        gravity(c.ground.gravity_time_constant_s),
        ground(c.ground),
        negatives(c.negative, c.voi),
        obstacles(c.obstacles, c.voi) {
    if (T) {
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) R(r, k) = (*T)(r, k);
      R_imu_cam0 = R;
    }
    if (image_size.width > 0 && image_size.height > 0) touch_buffers(image_size);
  }

  /// Sizes the frame's largest buffers for images of `size` and writes them once (the pages are
  /// then mapped), leaving them empty: the cold start's points (a 2x2 block's each), the ground
  /// fit's grid samples, the label images (two: the frame's and the previous one), the loose
  /// ground, the points' heights and flags, the feet's label table. (The histograms sized by the
  /// superpixel count or the focal length are left to the first frame.)
  void touch_buffers(const cv::Size& size) {
    const auto blocks = static_cast<std::size_t>(size.width / 2) * static_cast<std::size_t>(size.height / 2);
    cold_points.assign(blocks, fusion::SegmentationPoint{});
    cold_points.clear();
    height.assign(blocks, 0.0f), is_ground.assign(blocks, 0), in_voi.assign(blocks, 0);
    height.clear(), is_ground.clear(), in_voi.clear();
    ground.touch_buffers(size);
    for (int k = 0; k < 2; ++k) label_pool.push_back(cv::Mat::zeros(size, CV_16UC1));
    loose_ground = cv::Mat::zeros(size, CV_8UC1);
    touch_feet_buffers(feet_buffers, size.width);
  }

  SegmentationConfig config;
  std::optional<Eigen::Matrix3d> R_imu_cam0;  ///< v_imu = R * v_cam0
  GravityEstimator gravity;
  GroundTracker ground;
  NegativeDetector negatives;
  ObstacleSegmenter obstacles;
  BlockerMemory blocker_memory;
  IdAllocator ids;
  // The frame's buffers, kept from frame to frame (their memory only: every frame rewrites them),
  // so that after the first frames the stage allocates no large block: new memory page-faults at
  // its first touch (some 8 us a 4 kB page on the shared development machine), which made the
  // cold start's frames several times slower than the same work later.
  std::vector<fusion::SegmentationPoint> cold_points;
  GroundLabelBuffers ground_label_buffers;
  ObstacleFeetBuffers feet_buffers;
  cv::Mat loose_ground;
  std::vector<float> height;            ///< FrameContext::height's memory between frames
  std::vector<std::uint8_t> is_ground;  ///< ... is_ground's
  std::vector<std::uint8_t> in_voi;     ///< ... in_voi's
  /// The label images handed out: one that nobody else holds any more (the scene log's writer,
  /// previous_labels) is cleared and reused for the next frame's. At most kLabelPool of them.
  std::vector<cv::Mat> label_pool;
  cv::Mat previous_labels;
  int frames_since_model_start = 0;  ///< frames fused since the model last (re)started

  static constexpr std::size_t kLabelPool = 4;
  /// A zeroed CV_16U label image of `size`: a pooled one nobody else holds, else a new one (kept in
  /// the pool while it has room).
  cv::Mat zeroed_labels(const cv::Size& size);
};

cv::Mat SegmentationStage::Impl::zeroed_labels(const cv::Size& size) {
  for (cv::Mat& pooled : label_pool) {
    // refcount 1: the pool's own reference only. Others only ever drop theirs (atomically), so a
    // count of 1 stays 1 until the pool hands it out again.
    if (pooled.u != nullptr && pooled.u->refcount == 1 && pooled.size() == size) {
      pooled.setTo(0);
      return pooled;
    }
  }
  cv::Mat fresh = cv::Mat::zeros(size, CV_16UC1);
  if (label_pool.size() < kLabelPool) {
    label_pool.push_back(fresh);
  } else {
    // The pool is full of images still held (or of another size): replace one that is not held,
    // else hand out a new one unpooled.
    for (cv::Mat& pooled : label_pool) {
      if (pooled.u == nullptr || pooled.u->refcount == 1) {
        pooled = fresh;
        break;
      }
    }
  }
  return fresh;
}

SegmentationStage::SegmentationStage(const SegmentationConfig& config,
                                     const std::optional<cv::Matx44d>& T_imu_cam0, double budget_ms,
                                     const cv::Size& image_size)
    : Stage("segmentation", budget_ms), impl_(std::make_unique<Impl>(config, T_imu_cam0, image_size)) {}

SegmentationStage::~SegmentationStage() = default;

Result<SegmentationFrame> SegmentationStage::process(const SegmentationInput& in) {
  Impl& m = *impl_;
  if (in.disparity == nullptr || in.disparity->disparity.empty() ||
      in.disparity->disparity.type() != CV_32FC1) {
    return make_error(ErrorCode::kInvalidInput, "segmentation: needs a CV_32FC1 disparity map");
  }
  const pipeline::DisparityFrame& disp = *in.disparity;
  const pipeline::RectifiedGeometry& geo = disp.geometry;
  if (!(geo.f_px > 0) || !(geo.baseline_m > 0) || geo.size != disp.disparity.size()) {
    return make_error(ErrorCode::kInvalidInput, "segmentation: the disparity's geometry does not match it");
  }
  SegmentationFrame out;
  out.t = disp.t;
  out.index = disp.index;

  // Gravity in the camera frame: a direction, so only the rotation of T_imu_cam0 applies.
  std::optional<Eigen::Vector3d> down_cam;
  if (in.imu != nullptr && m.R_imu_cam0) {
    for (const recording::ImuSample& s : *in.imu) m.gravity.add(s);
    if (auto d = m.gravity.down_imu()) down_cam = m.R_imu_cam0->transpose() * *d;
  }

  FrameContext ctx;
  ctx.height.swap(m.height);  // the kept memory (back to m at the frame's end)
  ctx.is_ground.swap(m.is_ground);
  ctx.in_voi.swap(m.in_voi);
  ctx.geometry = geo;
  ctx.disparity = &disp.disparity;
  if (in.motion != nullptr) {
    ctx.T_curr_prev = in.motion->T_curr_prev;
    ctx.motion_confidence = in.motion->confidence;
  }
  if (in.fused == nullptr || in.fused->model_reset) {
    m.frames_since_model_start = 0;
  } else {
    ++m.frames_since_model_start;
  }
  const bool fused_has_points = in.fused != nullptr && !in.fused->points.empty();
  const bool warm = fused_has_points && m.frames_since_model_start >= m.config.cold_start_frames;
  const bool cold = !warm && m.config.cold_start_from_disparity;
  // The ground fit (serial) and the cold start's points read the disparity only: side by side.
  GroundEstimate ge;
  const auto fit_ground = [&] {
    ge = m.ground.update(disp.disparity, geo, down_cam, ctx.T_curr_prev, ctx.motion_confidence);
  };
  if (cold) {
    side_by_side(fit_ground, [&] { points_from_disparity(disp.disparity, geo, m.cold_points); });
    ctx.points = &m.cold_points;
    out.used_cold_start = true;
  } else {
    fit_ground();
    static const std::vector<fusion::SegmentationPoint> kNone;
    ctx.points = in.fused != nullptr ? &in.fused->points : &kNone;
  }
  ctx.ground = ge.plane;
  out.ground_measured = ge.source == GroundSource::kMeasured;
  if (ge.plane) out.ground = ge.plane->plane();

  if (in.dynamics != nullptr && !in.dynamics->superpixel_labels.empty()) {
    ctx.superpixels = in.dynamics->superpixel_labels;
    ctx.superpixel_scale = std::max(1, in.dynamics->superpixel_scale);
    ctx.superpixel_count = in.dynamics->superpixels;
  }
  if (!m.previous_labels.empty() && m.previous_labels.size() == geo.size)
    ctx.previous_labels = &m.previous_labels;

  const std::vector<std::uint8_t> ground_sp =
      label_ground_points(ctx, m.config.ground, m.config.voi, &m.ground_label_buffers);
  // Side by side: the obstacles (serial), and the ground's painting then the free space, whose
  // last part reads the negatives' result. The negatives (serial) run on the lane that needs them
  // first (once_flag; the other finds them done, or waits for them): after the obstacles' find or
  // after the painting and the free space's blockers, whichever ends first (where the obstacles
  // are the most of the work, the painting's lane; where the free space is, the obstacles'). They
  // draw their ids first, as they always have: the obstacles draw theirs (assign_ids) after them.
  // The rest reads the context only and writes outputs of its own.
  NegativeResult neg;
  std::once_flag negatives_found;
  const auto find_negatives = [&] {
    std::call_once(negatives_found, [&] { neg = m.negatives.process(ctx, m.ids); });
  };
  ObstacleResult obs;
  out.labels = m.zeroed_labels(geo.size);
  cv::Mat& loose_ground = m.loose_ground;
  side_by_side(
      [&] {
        ObstacleCandidates found = m.obstacles.find(ctx);
        find_negatives();
        obs = m.obstacles.assign_ids(std::move(found), m.ids);
      },
      [&] {
        paint_ground(ctx, ground_sp, m.config.ground, out.labels, loose_ground);
        const FreeSpaceBlockers blockers =
            free_space_blockers(ctx, m.config.free_space, m.config.voi, &m.blocker_memory);
        find_negatives();
        out.free_space = find_free_space(blockers, neg, m.config.free_space, m.config.voi);
      });
  // The label image: ground (painted in the lanes), then the negative obstacles over it, then the
  // obstacles' points.
  for (const auto& [px, id] : neg.pixels) {
    if (px.x >= 0 && px.y >= 0 && px.x < out.labels.cols && px.y < out.labels.rows) {
      out.labels.at<std::uint16_t>(px.y, px.x) = static_cast<std::uint16_t>(id);
    }
  }
  const auto& pts = *ctx.points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i < obs.point_object.size() && obs.point_object[i] > 0) {
      paint_point(out.labels, pts[i].pixel, 2, static_cast<std::uint16_t>(obs.point_object[i]));
    }
  }
  out.objects = std::move(obs.objects);
  extend_obstacle_feet(out.labels, disp.disparity, geo, ctx.ground, m.config.ground, out.objects,
                       &m.feet_buffers);
  drop_loose_ground(out.labels, loose_ground);  // after the feet: they walk over the loose ground
  out.objects.insert(out.objects.end(), neg.objects.begin(), neg.objects.end());
  out.points = pts.size();
  std::size_t ground_points = 0;  // a local sum: the compiler vectorises it
  for (std::uint8_t gnd : ctx.is_ground) ground_points += gnd;
  out.ground_points = ground_points;
  m.previous_labels = out.labels;
  m.height.swap(ctx.height);
  m.is_ground.swap(ctx.is_ground);
  m.in_voi.swap(ctx.in_voi);
  return out;
}

}  // namespace sov::segmentation
