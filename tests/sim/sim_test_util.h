#pragma once
// Helpers shared by the sov-sim tests: temporary folders and small recordings.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sov/sim/simulator.h"

namespace sov::sim::test {

/// A fresh folder under the temp dir, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("sov-sim-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline SimOptions small_options(const std::string& scenario, std::uint64_t seed, int frames,
                                const std::filesystem::path& out, int width = 320, int height = 180) {
  SimOptions o;
  o.scenario = scenario;
  o.seed = seed;
  o.frames = frames;
  o.width = width;
  o.height = height;
  o.out = out;
  return o;
}

inline std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace sov::sim::test
