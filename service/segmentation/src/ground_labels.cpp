#include "ground_labels.h"

#include <cmath>
#include <optional>

#include "parallel_chunks.h"
#include "sov/scene/labels.h"

namespace sov::segmentation {

namespace {

// The least work of a chunk of the parallel passes (parallel_chunks.h): below it a second thread
// costs more than it saves.
constexpr int kMinPointsPerChunk = 8192;
constexpr int kMinRowsPerChunk = 16;

}  // namespace

std::vector<std::uint8_t> label_ground_points(FrameContext& ctx, const GroundConfig& config,
                                              const SceneVolume& voi, GroundLabelBuffers* buffers) {
  const auto& pts = *ctx.points;
  const std::size_t n = pts.size();
  ctx.height.assign(n, 0.0f);
  ctx.is_ground.assign(n, 0);
  ctx.in_voi.assign(n, 1);
  if (!ctx.ground) return {};
  const GroundModel& g = *ctx.ground;
  const scene::VoiMembership in_volume = g.volume(voi);
  const Chunks point_chunks(static_cast<int>(n), kMinPointsPerChunk);
  parallel_chunks(point_chunks, [&](int, int begin, int end) {
    for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
      const float h = g.height(pts[i].p_cam);
      ctx.height[i] = h;
      ctx.is_ground[i] = std::abs(h) < config.inlier_m ? 1 : 0;
      ctx.in_voi[i] = in_volume.contains(pts[i].p_cam.x(), pts[i].p_cam.y(), pts[i].p_cam.z()) ? 1 : 0;
    }
  });
  if (ctx.superpixels.empty() || ctx.superpixel_count <= 0) return {};
  const SuperpixelLookup superpixel(ctx);
  // The vote: a point is for the ground when it fits the plane now or was ground in the previous
  // frame (its label at the pixel it had then). Each chunk counts into its own histograms, summed
  // after (integer counts: the same sums in any order).
  const auto sp_count = static_cast<std::size_t>(ctx.superpixel_count);
  const bool have_disparity = ctx.disparity != nullptr && !ctx.disparity->empty();
  constexpr int kStep = 4;
  const Chunks row_chunks(have_disparity ? (ctx.disparity->rows - kStep / 2 + kStep - 1) / kStep : 0,
                          kMinRowsPerChunk);
  const auto hist_count = static_cast<std::size_t>(std::max(point_chunks.count, row_chunks.count));
  GroundLabelBuffers local;
  GroundLabelBuffers& buf = buffers != nullptr ? *buffers : local;
  std::vector<int>& chunk_votes = buf.votes;
  std::vector<int>& chunk_counts = buf.counts;
  // The confirmed points of each superpixel, and those of them under the plane by more than
  // lower_surface_m (GroundConfig: a lower surface).
  std::vector<int>& chunk_samples = buf.samples;
  std::vector<int>& chunk_below = buf.below;
  for (std::vector<int>* h : {&chunk_votes, &chunk_counts, &chunk_samples, &chunk_below})
    h->assign(hist_count * sp_count, 0);
  const cv::Mat* prev = ctx.previous_labels;
  const bool have_prev = prev != nullptr && !prev->empty();
  parallel_chunks(point_chunks, [&](int c, int begin, int end) {
    int* votes = chunk_votes.data() + static_cast<std::size_t>(c) * sp_count;
    int* counts = chunk_counts.data() + static_cast<std::size_t>(c) * sp_count;
    int* samples = chunk_samples.data() + static_cast<std::size_t>(c) * sp_count;
    int* below = chunk_below.data() + static_cast<std::size_t>(c) * sp_count;
    for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
      const auto sp = static_cast<std::size_t>(superpixel.of(pts[i].pixel));
      ++counts[sp];
      if (pts[i].confidence >= config.lower_surface_min_confidence) {
        ++samples[sp];
        if (ctx.height[i] < -config.lower_surface_m) ++below[sp];
      }
      bool ground = ctx.is_ground[i] != 0;
      if (!ground && have_prev && pts[i].pixel_prev.x >= 0 && pts[i].pixel_prev.y >= 0) {
        const int u = static_cast<int>(pts[i].pixel_prev.x + 0.5f),
                  v = static_cast<int>(pts[i].pixel_prev.y + 0.5f);
        if (u < prev->cols && v < prev->rows) ground = prev->at<std::uint16_t>(v, u) == scene::kLabelGround;
      }
      if (ground) ++votes[sp];
    }
  });
  // The current disparity votes too (every 4th pixel, as a measurement of the plane itself):
  // where the fused model has not confirmed its points yet (new ground at the image's bottom, a
  // region it lost) the superpixels still know the ground.
  if (have_disparity) {
    const GroundModel& gm = *ctx.ground;
    const pipeline::RectifiedGeometry& geo = ctx.geometry;
    const double fb = geo.f_px * geo.baseline_m, inv_f = 1.0 / geo.f_px;
    const int cols = ctx.disparity->cols;
    std::vector<int>& sp_column = buf.sp_column;
    sp_column.resize(static_cast<std::size_t>(std::max(0, cols)));
    for (int u = 0; u < cols; ++u)
      sp_column[static_cast<std::size_t>(u)] = std::min(u / ctx.superpixel_scale, ctx.superpixels.cols - 1);
    parallel_chunks(row_chunks, [&](int c, int begin, int end) {
      int* votes = chunk_votes.data() + static_cast<std::size_t>(c) * sp_count;
      int* counts = chunk_counts.data() + static_cast<std::size_t>(c) * sp_count;
      for (int row = begin; row < end; ++row) {
        const int v = kStep / 2 + row * kStep;
        const float* drow = ctx.disparity->ptr<float>(v);
        const int* srow =
            ctx.superpixels.ptr<int>(std::min(v / ctx.superpixel_scale, ctx.superpixels.rows - 1));
        const double base = gm.up.y() * (v + 0.5 - geo.cy) * inv_f + gm.up.z();
        for (int u = kStep / 2; u < cols; u += kStep) {
          if (!(drow[u] > 0)) continue;
          const double h = (gm.up.x() * (u + 0.5 - geo.cx) * inv_f + base) * (fb / drow[u]) + gm.d;
          const auto sp = static_cast<std::size_t>(srow[sp_column[static_cast<std::size_t>(u)]]);
          ++counts[sp];
          if (std::abs(h) < config.inlier_m) ++votes[sp];
        }
      }
    });
  }
  std::vector<std::uint8_t> ground_sp(sp_count, 0);
  for (std::size_t k = 0; k < sp_count; ++k) {
    int votes = 0, counts = 0, samples = 0, below = 0;
    for (std::size_t c = 0; c < hist_count; ++c) {
      votes += chunk_votes[c * sp_count + k];
      counts += chunk_counts[c * sp_count + k];
      samples += chunk_samples[c * sp_count + k];
      below += chunk_below[c * sp_count + k];
    }
    if (samples >= 3 &&
        static_cast<float>(below) >= config.lower_surface_share * static_cast<float>(samples)) {
      ground_sp[k] = kSuperpixelLower;
    } else if (counts >= 3 &&
               static_cast<float>(votes) >= config.superpixel_vote * static_cast<float>(counts)) {
      ground_sp[k] = kSuperpixelGround;
    }
  }
  parallel_chunks(point_chunks, [&](int, int begin, int end) {
    for (auto i = static_cast<std::size_t>(begin); i < static_cast<std::size_t>(end); ++i) {
      if (ctx.is_ground[i] != 0 || std::abs(ctx.height[i]) >= config.grow_max_m) continue;
      if (ground_sp[static_cast<std::size_t>(superpixel.of(pts[i].pixel))] == kSuperpixelGround)
        ctx.is_ground[i] = 1;
    }
  });
  return ground_sp;
}

void paint_ground(const FrameContext& ctx, const std::vector<std::uint8_t>& ground_superpixels,
                  const GroundConfig& config, cv::Mat& labels, cv::Mat& loose) {
  loose.create(labels.size(), CV_8UC1);  // keeps its memory at the same size
  loose.setTo(0);
  if (!ctx.ground) return;
  const LabelBand band(config, ctx.ground->d, ctx.geometry);
  const auto& pts = *ctx.points;
  const bool have_superpixels = !ground_superpixels.empty() && !ctx.superpixels.empty();
  const std::optional<SuperpixelLookup> superpixel =
      have_superpixels ? std::optional<SuperpixelLookup>(std::in_place, ctx) : std::nullopt;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (ctx.is_ground[i] == 0) continue;
    if (superpixel &&
        ground_superpixels[static_cast<std::size_t>(superpixel->of(pts[i].pixel))] == kSuperpixelLower) {
      continue;
    }
    paint_point(labels, pts[i].pixel, 2, scene::kLabelGround);
    const bool in_band = band.contains(ctx.height[i], pts[i].p_cam.z());
    paint_point<std::uint8_t>(loose, pts[i].pixel, 2, in_band ? 0 : 1);
  }
  if (ground_superpixels.empty() || ctx.disparity == nullptr) return;
  const GroundModel& g = *ctx.ground;
  const pipeline::RectifiedGeometry& geo = ctx.geometry;
  const double fb = geo.f_px * geo.baseline_m, inv_f = 1.0 / geo.f_px;
  // Height of the pixel's 3-D point: up . r * z + d with z = fb / disparity. Decided on every 2x2
  // block's top-left pixel (the model's resolution) and written to the block. A pair of rows reads
  // and writes only its own rows: the pairs run in parallel.
  std::vector<int> sp_column(static_cast<std::size_t>(labels.cols));
  for (int u = 0; u < labels.cols; ++u)
    sp_column[static_cast<std::size_t>(u)] = std::min(u / ctx.superpixel_scale, ctx.superpixels.cols - 1);
  parallel_chunks(Chunks((labels.rows + 1) / 2, kMinRowsPerChunk), [&](int, int begin, int end) {
    for (int v = 2 * begin; v < 2 * end; v += 2) {
      const float* drow = ctx.disparity->ptr<float>(v);
      auto* lrow = labels.ptr<std::uint16_t>(v);
      auto* lrow2 = v + 1 < labels.rows ? labels.ptr<std::uint16_t>(v + 1) : nullptr;
      std::uint8_t* mrow[2] = {loose.ptr<std::uint8_t>(v),
                               lrow2 != nullptr ? loose.ptr<std::uint8_t>(v + 1) : nullptr};
      const int* srow =
          ctx.superpixels.ptr<int>(std::min(v / ctx.superpixel_scale, ctx.superpixels.rows - 1));
      const double y = (v + 1.0 - geo.cy) * inv_f;
      const double base = g.up.y() * y + g.up.z();
      for (int u = 0; u < labels.cols; u += 2) {
        if (!(drow[u] > 0)) continue;
        if (ground_superpixels[static_cast<std::size_t>(srow[sp_column[static_cast<std::size_t>(u)]])] !=
            kSuperpixelGround) {
          continue;
        }
        const double z = fb / drow[u];
        const double h = (g.up.x() * (u + 1.0 - geo.cx) * inv_f + base) * z + g.d;
        if (std::abs(h) >= config.grow_max_m) continue;
        // In the band the current disparity confirms the ground (a point painted loose included);
        // outside it a pixel newly painted ground is loose.
        const std::uint8_t is_loose = band.contains(static_cast<float>(h), static_cast<float>(z)) ? 0 : 1;
        const int u1 = std::min(u + 1, labels.cols - 1);
        for (int uu = u; uu <= u1; ++uu) {
          for (int r = 0; r < 2; ++r) {
            std::uint16_t* l = r == 0 ? lrow : lrow2;
            if (l == nullptr) continue;
            if (l[uu] == scene::kLabelNone) {
              l[uu] = scene::kLabelGround;
              mrow[r][uu] = is_loose;
            } else if (l[uu] == scene::kLabelGround && is_loose == 0) {
              mrow[r][uu] = 0;
            }
          }
        }
      }
    }
  });
}

void drop_loose_ground(cv::Mat& labels, const cv::Mat& loose) {
  if (loose.size() != labels.size()) return;
  parallel_chunks(Chunks(labels.rows, kMinRowsPerChunk), [&](int, int begin, int end) {
    for (int v = begin; v < end; ++v) {
      auto* lrow = labels.ptr<std::uint16_t>(v);
      const std::uint8_t* mrow = loose.ptr<std::uint8_t>(v);
      // A select, not a branch: the compiler vectorises it.
      for (int u = 0; u < labels.cols; ++u) {
        lrow[u] = mrow[u] != 0 && lrow[u] == scene::kLabelGround ? scene::kLabelNone : lrow[u];
      }
    }
  });
}

}  // namespace sov::segmentation
