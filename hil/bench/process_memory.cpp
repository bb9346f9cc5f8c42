#include "process_memory.h"

#include <fstream>
#include <string>

namespace sov::bench {

ProcessMemory read_process_memory() {
  ProcessMemory m;
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmRSS:") {
      in >> m.rss_kib;
    } else if (key == "VmHWM:") {
      in >> m.peak_kib;
    }
    in.ignore(1 << 16, '\n');
  }
  return m;
}

}  // namespace sov::bench
