#include "dynamics.h"

#include <algorithm>

namespace sov::fusion {

DynamicsEstimator::DynamicsEstimator(const FusionConfig& config) : config_(config) {
  slic_params_.max_superpixels = config.max_superpixels;
  slic_params_.max_width = config.superpixel_max_width;
  slic_params_.iterations = config.superpixel_iterations;
  slic_params_.compactness = config.superpixel_compactness;
  slic_params_.disparity_weight = config.superpixel_disparity_weight;
}

Result<DynamicMap> DynamicsEstimator::estimate(const GlobalModel& model, const FusionInput& in) {
  if (auto s = validate_input(in); !s) return s.error();
  const pipeline::RectifiedFrame& f = *in.frame;
  const pipeline::RectifiedGeometry& g = f.geometry;
  const int w = g.size.width, h = g.size.height;
  const std::vector<ModelPoint>& pts = model.points();
  const cv::Mat& map = model.fusion_map();
  const cv::Mat& cdiff = model.colour_diff();
  // Candidates and voters are per model pixel (a block of sc x sc input pixels).
  const cv::Size msize = model.model_size();
  const int mw = msize.width, mh = msize.height, sc = model.downscale();

  candidates_.create(msize, CV_8UC1);
  voters_.create(msize, CV_8UC1);
  const cv::Mat& assoc = model.associations();
  for (int v = 0; v < mh; ++v) {
    const int* mrow = map.ptr<int>(v);
    const float* cdrow = cdiff.ptr<float>(v);
    const std::uint8_t* arow = assoc.ptr<std::uint8_t>(v);
    std::uint8_t* crow = candidates_.ptr<std::uint8_t>(v);
    std::uint8_t* vrow = voters_.ptr<std::uint8_t>(v);
    for (int u = 0; u < mw; ++u) {
      crow[u] = 0;
      const auto a = static_cast<Association>(arow[u]);
      // Only attempted fusions vote: a pixel without a measurement or without a model point (a new
      // point) is no evidence either way; its superpixel labels it.
      vrow[u] = a == Association::kNoMeasurement || a == Association::kNoPoint ? 0 : 1;
      if (vrow[u] == 0) continue;
      const ModelPoint& p = pts[static_cast<std::size_t>(mrow[u])];
      if (a == Association::kFuse) {
        // Fused with a point of a dynamic object: it still belongs to it until it has gained
        // confidence (a dynamic object that stops becomes static).
        if (p.dynamic != 0 && p.confidence + 1 < config_.min_confidence) crow[u] = 255;
        continue;
      }
      // Seen through the model point: the point was in front and has gone, the measurement is the
      // background it uncovered, not a moving thing.
      if (a == Association::kSeenThrough) continue;
      if (p.dynamic != 0 || cdrow[u] > config_.dynamic_grey_levels) crow[u] = 255;
    }
  }

  slic_.segment(f.left_grey, in.disparity->disparity, slic_params_);
  const int n = slic_.count();
  votes_.assign(static_cast<std::size_t>(n), 0);
  counts_.assign(static_cast<std::size_t>(n), 0);
  const cv::Mat& labels = slic_.small_labels();
  const int s = slic_.scale();
  // A model pixel votes in the superpixel of its block's top-left input pixel.
  for (int v = 0; v < mh; ++v) {
    const int* lrow = labels.ptr<int>(std::min(v * sc / s, labels.rows - 1));
    const std::uint8_t* crow = candidates_.ptr<std::uint8_t>(v);
    const std::uint8_t* mrow = voters_.ptr<std::uint8_t>(v);
    for (int u = 0; u < mw; ++u) {
      if (mrow[u] == 0) continue;
      const auto l = static_cast<std::size_t>(lrow[std::min(u * sc / s, labels.cols - 1)]);
      ++counts_[l];
      if (crow[u] != 0) ++votes_[l];
    }
  }
  DynamicMap out;
  out.t = f.t;
  out.index = f.index;
  out.superpixels = n;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    // A vote needs a few measured pixels: a superpixel of sky with two stray disparities decides nothing.
    const bool dyn = counts_[k] * sc * sc >= 8 &&
                     static_cast<float>(votes_[k]) >= config_.dynamic_vote * static_cast<float>(counts_[k]);
    votes_[k] = dyn ? 1 : 0;
    if (dyn) ++out.dynamic_superpixels;
  }
  out.superpixel_labels = labels.clone();  // ~14 k labels: the tracker's buffer is reused next frame
  out.superpixel_scale = s;
  out.dynamic = reuse_output(dynamic_out_, g.size, CV_8UC1);
  if (out.dynamic_superpixels == 0) {
    out.dynamic.setTo(0);
  } else {
    // Superpixels are constant over the label image's pixels (s x s input pixels): one input row
    // is written per label row, in runs, and copied to the rows that share it.
    for (int v0 = 0; v0 < h; v0 += s) {
      const int* lrow = labels.ptr<int>(std::min(v0 / s, labels.rows - 1));
      std::uint8_t* orow = out.dynamic.ptr<std::uint8_t>(v0);
      for (int x = 0; x * s < w; ++x) {
        const std::uint8_t val =
            votes_[static_cast<std::size_t>(lrow[std::min(x, labels.cols - 1)])] != 0 ? 255 : 0;
        std::fill(orow + x * s, orow + std::min(w, (x + 1) * s), val);
      }
      for (int v = v0 + 1; v < std::min(h, v0 + s); ++v)
        std::copy(orow, orow + w, out.dynamic.ptr<std::uint8_t>(v));
    }
  }
  return out;
}

}  // namespace sov::fusion
