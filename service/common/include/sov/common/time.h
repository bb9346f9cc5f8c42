#pragma once
// \brief Timestamps are integer nanoseconds everywhere (FORMATS.md).

#include <chrono>
#include <cstdint>

namespace sov {

using TimestampNs = std::int64_t;

/// \brief Monotonic clock of the daemon, in nanoseconds.
inline TimestampNs monotonic_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace sov
