#pragma once
// \brief Lock-free hand-off of the newest value from one writer thread to one reader thread
// (the pipeline to the audio render thread): three preallocated slots and one atomic byte.
// The writer never waits for the reader and the reader never sees a half-written slot; values the
// reader did not fetch in time are replaced by newer ones (the newest scene is what matters).

#include <array>
#include <atomic>
#include <cstdint>

namespace sov::audio {

template <typename T>
class TripleBuffer {
 public:
  /// Writer: the slot to fill; publish() hands it over.
  T& write_slot() { return slots_[write_]; }
  void publish() {
    const std::uint8_t prev =
        shared_.exchange(static_cast<std::uint8_t>(write_ | kFresh), std::memory_order_acq_rel);
    write_ = prev & kIndex;
  }

  /// Reader: takes the newest published slot if there is one since the last fetch.
  bool fetch() {
    if ((shared_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t prev = shared_.exchange(read_, std::memory_order_acq_rel);
    read_ = prev & kIndex;
    return true;
  }
  const T& read_slot() const { return slots_[read_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free);
  std::array<T, 3> slots_{};
  std::uint8_t write_ = 0;               // writer's own
  std::uint8_t read_ = 1;                // reader's own
  std::atomic<std::uint8_t> shared_{2};  // the one in between, with the fresh bit
};

}  // namespace sov::audio
