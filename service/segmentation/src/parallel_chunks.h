#pragma once
// How the segmentation's per-pixel and per-point passes use the cores: contiguous chunks of an
// index range on OpenCV's workers (cv::parallel_for_, as the disparity stage's row loops do; with
// cv::setNumThreads(1) every chunk runs on the calling thread, in order). Internal to the component.

#include <algorithm>
#include <cstdint>

#include <opencv2/core/utility.hpp>

namespace sov::segmentation {

/// \brief The chunks of [0, n): at most kMaxChunks of at least min_chunk each. The split depends on
/// n only, never on the thread count, so a chunk's partial result (a histogram, a maximum) is the
/// same on every machine.
struct Chunks {
  static constexpr int kMaxChunks = 8;

  Chunks(int n_items, int min_chunk)
      : n(std::max(0, n_items)), count(std::clamp(n / std::max(1, min_chunk), 1, kMaxChunks)) {}
  int begin(int chunk) const { return static_cast<int>(static_cast<std::int64_t>(n) * chunk / count); }
  int end(int chunk) const { return begin(chunk + 1); }

  int n;
  int count;
};

/// Runs body(chunk, begin, end) for every chunk of `chunks`, in parallel. The bodies must write
/// disjoint outputs (their own rows, points or per-chunk accumulators), so the result is the one
/// of a serial loop.
template <typename Body>
void parallel_chunks(const Chunks& chunks, Body&& body) {
  if (chunks.count <= 1) {
    body(0, 0, chunks.n);
    return;
  }
  cv::parallel_for_(cv::Range(0, chunks.count), [&](const cv::Range& r) {
    for (int c = r.start; c < r.end; ++c) body(c, chunks.begin(c), chunks.end(c));
  });
}

}  // namespace sov::segmentation
