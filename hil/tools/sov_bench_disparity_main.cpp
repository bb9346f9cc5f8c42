// sov-bench-disparity: per-frame time of the disparity stage on a recording's frames.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <vector>

#include <sys/resource.h>
#include <opencv2/core/utility.hpp>

#include "sov/common/cli.h"
#include "sov/pipeline/disparity_stage.h"
#include "sov/pipeline/rectify_stage.h"
#include "sov/recording/recording.h"

using namespace sov;

namespace {

long minor_page_faults() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_minflt;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double frac = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - frac) + v[i + 1] * frac : v[i];
}

struct Variant {
  Variant(const char* n, const pipeline::DisparityConfig& c) : name(n), stage(c, 1e9) {}
  const char* name;
  pipeline::DisparityStage stage;
  std::vector<double> ms;
  std::vector<double> cpu_ms;  ///< process CPU time, all threads: load-independent cost
  std::vector<double> faults;  ///< minor page faults (each costs ~10 us on the shared dev VM)
};

}  // namespace

int main(int argc, char** argv) {
  cli::Parser p(
      "sov-bench-disparity", "REC [--frames N] [--repeat K] [--compare-full] [--compare-refine]",
      "Times the disparity stage (default configuration) on the rectified frames of REC at\n"
      "the recording's resolution and prints the median and p95 ms per frame, the number of\n"
      "OpenCV threads and the median process CPU time (all threads: on a shared, loaded\n"
      "machine the wall time grows, the CPU time hardly). --compare-full also times the\n"
      "full-resolution matcher, --compare-refine the stage with the former sub-pixel step (7 px box,\n"
      "no blur, texture >= 1, steps <= 0.5 px) and without one, interleaved frame by frame so\n"
      "all see the same load.\n"
      "Exit 2 on a bad input.");
  p.set_positionals("REC", 1, 1);
  p.add_option("--frames", "N", "use the first N frames (default: all)");
  p.add_option("--repeat", "K", "run each frame K times (default 1)");
  p.add_switch("--compare-full", "also time half_resolution = false");
  p.add_switch("--compare-refine", "also time the former sub-pixel step and none");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  auto frames_opt = p.int_value("--frames", 1, 1'000'000);
  auto repeat_opt = p.int_value("--repeat", 1, 1000);
  if (!frames_opt || !repeat_opt) {
    // The parser's message already names the program.
    std::cerr << (!frames_opt ? frames_opt.error() : repeat_opt.error()).message << "\n";
    return cli::kUsageExit;
  }
  auto rec = recording::RecordingReader::open(p.positionals()[0]);
  if (!rec) {
    std::cerr << "sov-bench-disparity: " << rec.error().message << "\n";
    return cli::kUsageExit;
  }
  const std::size_t n =
      std::min(rec->frame_count(), static_cast<std::size_t>(frames_opt->value_or(1'000'000)));
  const int repeat = static_cast<int>(repeat_opt->value_or(1));
  if (n == 0) {
    std::cerr << "sov-bench-disparity: " << p.positionals()[0] << ": no frames\n";
    return cli::kUsageExit;
  }
  pipeline::RectifyStage rectify(rec->calibration(), 1e9);
  std::vector<std::unique_ptr<Variant>> variants;  // a stage is not movable
  variants.push_back(std::make_unique<Variant>("default", pipeline::DisparityConfig{}));
  if (p.has("--compare-full")) {
    pipeline::DisparityConfig full;
    full.half_resolution = false;
    variants.push_back(std::make_unique<Variant>("full-resolution", full));
  }
  if (p.has("--compare-refine")) {
    pipeline::DisparityConfig former;
    former.refine_window = 7;
    former.refine_blur_sigma = 0.0f;
    former.refine_min_texture = 1.0f;
    former.refine_max_step_px = 0.5f;
    variants.push_back(std::make_unique<Variant>("former-refine", former));
    pipeline::DisparityConfig none;
    none.refine_window = 0;
    variants.push_back(std::make_unique<Variant>("no-refine", none));
  }
  cv::Size size;
  for (std::size_t i = 0; i < n; ++i) {
    auto images = rec->load_frame(i);
    if (!images) {
      std::cerr << "sov-bench-disparity: " << images.error().message << "\n";
      return cli::kUsageExit;
    }
    pipeline::StereoFrame frame;
    frame.t = images->t;
    frame.index = static_cast<std::int64_t>(i);
    frame.left = images->left;
    frame.right = images->right;
    auto rectified = rectify.process(frame);
    if (!rectified) {
      std::cerr << "sov-bench-disparity: " << rectified.error().message << "\n";
      return cli::kUsageExit;
    }
    size = rectified->left_grey.size();
    for (int k = 0; k < repeat; ++k) {
      for (auto& v : variants) {
        const long f0 = minor_page_faults();
        const std::clock_t c0 = std::clock();
        const auto t0 = std::chrono::steady_clock::now();
        auto out = v->stage.process(*rectified);
        const auto t1 = std::chrono::steady_clock::now();
        const std::clock_t c1 = std::clock();
        const long f1 = minor_page_faults();
        if (!out) {
          std::cerr << "sov-bench-disparity: " << out.error().message << "\n";
          return 1;
        }
        v->ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        v->cpu_ms.push_back(1000.0 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC);
        v->faults.push_back(static_cast<double>(f1 - f0));
      }
    }
  }
  std::printf("%dx%d, %zu frames x %d, OpenCV threads %d\n", size.width, size.height, n, repeat,
              cv::getNumThreads());
  for (const auto& v : variants) {
    std::printf(
        "%-16s %d disparities: median %.1f ms  p95 %.1f ms  (%zu runs); CPU time median %.1f ms; "
        "median %.0f page faults\n",
        v->name, v->stage.num_disparities(), percentile(v->ms, 50), percentile(v->ms, 95), v->ms.size(),
        percentile(v->cpu_ms, 50), percentile(v->faults, 50));
  }
  return 0;
}
