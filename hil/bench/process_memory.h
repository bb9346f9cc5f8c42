#pragma once
// Resident and peak memory of this process, from /proc/self/status (Linux).

#include <cstdint>

namespace sov::bench {

struct ProcessMemory {
  std::int64_t rss_kib = -1;   ///< VmRSS: resident now; -1 when unknown
  std::int64_t peak_kib = -1;  ///< VmHWM: the resident high-water mark
};

ProcessMemory read_process_memory();

}  // namespace sov::bench
