#pragma once
// How the segmentation's per-pixel and per-point passes use the cores: contiguous chunks of an
// index range on OpenCV's workers (cv::parallel_for_, as the disparity stage's row loops do; with
// cv::setNumThreads(1) every chunk runs on the calling thread, in order), and two independent
// passes side by side (side_by_side). Internal to the component.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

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

/// Where each chunk of a pass that keeps some of its items writes them, so that they lie in the
/// serial loop's order: count(chunk, begin, end) returns how many the chunk keeps (the chunks in
/// parallel); the chunk then writes its items from offsets[chunk] on. offsets.back() is the total.
template <typename Count>
std::vector<std::size_t> chunk_offsets(const Chunks& chunks, Count&& count) {
  std::vector<std::size_t> offsets(static_cast<std::size_t>(chunks.count) + 1, 0);
  parallel_chunks(chunks, [&](int chunk, int begin, int end) {
    offsets[static_cast<std::size_t>(chunk) + 1] = count(chunk, begin, end);
  });
  for (std::size_t c = 1; c < offsets.size(); ++c) offsets[c] += offsets[c - 1];
  return offsets;
}

/// Runs first() and second() side by side on OpenCV's workers, and returns when both are done;
/// with cv::setNumThreads(1) (or called inside a parallel loop already) first(), then second(), on
/// the calling thread. For passes that are serial, or only partly parallel: OpenCV runs a
/// parallel_for_ nested in another one on its calling thread, so the passes' own parallel_chunks
/// run serially, each pass on its core. The two must read only what neither writes and write
/// disjoint outputs: the result is that of first(); second();.
template <typename First, typename Second>
void side_by_side(First&& first, Second&& second) {
  cv::parallel_for_(
      cv::Range(0, 2),
      [&](const cv::Range& r) {
        for (int k = r.start; k < r.end; ++k) {
          if (k == 0) {
            first();
          } else {
            second();
          }
        }
      },
      2);
}

}  // namespace sov::segmentation
