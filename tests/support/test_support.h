#pragma once
// Shared helpers of the test suites: temporary folders, small recordings, running a program.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sov/recording/recording.h"

namespace sov::test {

/// A fresh folder under the test temp dir, removed when the object goes.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::path(::testing::TempDir()) / "sov-test-XXXXXX").string();
    char* made = ::mkdtemp(tmpl.data());
    EXPECT_NE(made, nullptr);
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// A textured image that stereo can match: smooth random blobs.
inline cv::Mat textured_image(int width, int height, int seed) {
  cv::Mat small(height / 4 + 1, width / 4 + 1, CV_8UC1);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(small, cv::RNG::UNIFORM, 0, 255);
  cv::Mat out;
  cv::resize(small, out, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  return out;
}

/// Writes a small valid rectified recording of `frames` frames (right = left shifted by 4 px).
inline void write_small_recording(const std::filesystem::path& dir, int frames = 3, int width = 64,
                                  int height = 48) {
  auto calib =
      recording::StereoCalibration::rectified_rig(width, height, 50.0, width / 2.0, height / 2.0, 0.12);
  auto writer = recording::RecordingWriter::create(dir, calib);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  for (int i = 0; i < frames; ++i) {
    cv::Mat left = textured_image(width, height, i + 1);
    cv::Mat right(left.size(), left.type(), cv::Scalar(0));
    left.colRange(4, width).copyTo(right.colRange(0, width - 4));
    ASSERT_TRUE(writer->add_frame(1'000'000'000LL + i * 66'666'667LL, left, right).ok());
  }
  ASSERT_TRUE(writer->close().ok());
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

/// Result of running a program: its exit code and what it wrote to stderr.
struct RunResult {
  int exit_code = -1;
  std::string err;
  std::string out;
};

/// Runs a shell command line, capturing stdout and stderr into files of `scratch`.
inline RunResult run_command(const std::string& command, const std::filesystem::path& scratch) {
  const auto out = scratch / "stdout.txt";
  const auto err = scratch / "stderr.txt";
  const std::string line = command + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(line.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

/// How many times slower than a native run this run may be (SOV_TEST_TIME_SCALE, default 1; the
/// aarch64 test preset sets it for qemu-aarch64). Tests multiply budgets that depend on the machine's
/// speed by it (a stage's stall limit in a daemon's configuration), never a protocol's timing.
inline int time_scale() {
  const char* v = std::getenv("SOV_TEST_TIME_SCALE");
  const int scale = v != nullptr ? std::atoi(v) : 1;
  return scale >= 1 ? scale : 1;
}

inline std::filesystem::path shared_data_dir() {
  return SOV_SHARED_DATA_DIR;
}
inline std::filesystem::path bin_dir() {
  return SOV_BIN_DIR;
}

}  // namespace sov::test
