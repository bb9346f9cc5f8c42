// sov-bench: runs the daemon's pipeline (through the same replay path as `sovd replay`) on a
// simulated walk, or on a given recording, and prints per-stage median/p95/max milliseconds, memory
// and frames per second; with --window, a line every N frames shows whether time and memory stay
// flat over a long walk; a last line sums one stage (--stage, default segmentation) up against its
// budget at the frame size. A benchmark, not a test: it asserts nothing.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "process_memory.h"
#include "sov/common/cli.h"
#include "sov/eval/percentile.h"
#include "sov/replay/replay.h"
#include "sov/sim/simulator.h"

namespace {
namespace fs = std::filesystem;

using sov::eval::percentile;

double mib(std::int64_t kib) {
  return static_cast<double>(kib) / 1024.0;
}

/// Simulates in a child process so that the simulator's memory is not counted in this one's peak.
int simulate(const sov::sim::SimOptions& options) {
  const pid_t pid = fork();
  if (pid < 0) return 1;
  if (pid == 0) {
    const sov::Status s = sov::sim::write_recording(options);
    if (!s) std::fprintf(stderr, "sov-bench: simulation failed: %s\n", s.error().message.c_str());
    _exit(s ? 0 : 1);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return 1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

struct Window {
  std::vector<double> frame_ms;
  std::size_t first = 0;
};

}  // namespace

int main(int argc, char** argv) {
  sov::cli::Parser p("sov-bench", "[REC] [options]",
                     "Runs the pipeline on a simulated walk (or on the recording REC) and prints per-stage\n"
                     "median/p95/max ms, memory and frames per second.");
  p.set_positionals("REC (optional: a recording instead of a simulated walk)", 0, 1);
  p.add_option("--scenario", "NAME", "simulated scenario (default street)");
  p.add_option("--seed", "N", "simulation seed (default 1)");
  p.add_option("--frames", "N", "frames to simulate (default 150)");
  p.add_option("--width", "W", "simulated width (default 1280)");
  p.add_option("--height", "H", "simulated height (default 720)");
  p.add_option("--keep", "DIR", "write the simulated recording to DIR (absent or empty) and keep it");
  p.add_option("--window", "N", "print time and memory every N frames (default 100)");
  p.add_option(
      "--stage", "NAME",
      "the stage whose median and p95 at the frame size are summed up against its budget at the end\n"
      "(default segmentation)");
  p.add_option("--times", "FILE", "append every frame's stage times to FILE, lines `frame stage ms`");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;

  auto number = [&](const char* flag, std::int64_t lo, std::int64_t hi, std::int64_t def) -> std::int64_t {
    auto v = p.int_value(flag, lo, hi);
    if (!v) {
      std::cerr << v.error().message << "\n";
      std::exit(sov::cli::kUsageExit);
    }
    return v->value_or(def);
  };
  const std::int64_t window = number("--window", 1, 1'000'000, 100);

  fs::path rec;
  fs::path temp;
  if (!p.positionals().empty()) {
    rec = p.positionals()[0];
  } else {
    sov::sim::SimOptions sim;
    sim.scenario = p.value("--scenario").value_or("street");
    sim.seed = static_cast<std::uint64_t>(number("--seed", 0, INT64_MAX, 1));
    sim.frames = static_cast<int>(number("--frames", 1, 100000, 150));
    sim.width = static_cast<int>(number("--width", 16, 8192, 1280));
    sim.height = static_cast<int>(number("--height", 16, 8192, 720));
    if (auto keep = p.value("--keep")) {
      sim.out = *keep;
    } else {
      std::string pattern = (fs::temp_directory_path() / "sov-bench-XXXXXX").string();
      if (!mkdtemp(pattern.data())) {
        std::perror("sov-bench: mkdtemp");
        return 1;
      }
      temp = pattern;
      sim.out = temp / "rec";
    }
    if (auto s = sov::sim::validate_options(sim); !s) {
      std::cerr << "sov-bench: " << s.error().message << "\n";
      return sov::cli::kUsageExit;
    }
    std::fprintf(stderr, "sov-bench: simulating %s seed %llu, %d frames %dx%d ...\n", sim.scenario.c_str(),
                 static_cast<unsigned long long>(sim.seed), sim.frames, sim.width, sim.height);
    if (simulate(sim) != 0) return 1;
    rec = sim.out;
  }

  const std::string report_stage = p.value("--stage").value_or("segmentation");
  std::FILE* times = nullptr;
  if (auto path = p.value("--times")) {
    times = std::fopen(path->c_str(), "a");
    if (times == nullptr) {
      std::perror("sov-bench: --times");
      return 1;
    }
  }
  cv::Size frame_size;
  std::map<std::string, std::vector<double>> stage_ms;
  std::vector<std::string> order;
  std::vector<double> all_frame_ms;
  Window w;
  std::size_t frame = 0;
  std::printf("%-13s %12s %12s %10s %13s\n", "frames", "mean ms", "p95 ms", "RSS MiB", "model points");
  auto observer = [&](const sov::pipeline::StereoFrame& in, const sov::pipeline::PipelineOutput& out) {
    frame_size = in.left.size();
    double total = 0;
    for (const auto& [name, ms] : out.scene.stages_ms) {
      if (!stage_ms.count(name)) order.push_back(name);
      stage_ms[name].push_back(ms);
      total += ms;
      if (times != nullptr) std::fprintf(times, "%zu %s %.4f\n", frame, name.c_str(), ms);
    }
    all_frame_ms.push_back(total);
    w.frame_ms.push_back(total);
    ++frame;
    if (static_cast<std::int64_t>(w.frame_ms.size()) == window) {
      double sum = 0;
      for (double v : w.frame_ms) sum += v;
      const auto mem = sov::bench::read_process_memory();
      const std::string range = std::to_string(w.first) + "-" + std::to_string(frame - 1);
      std::printf("%-13s %12.2f %12.2f %10.1f %13zu\n", range.c_str(),
                  sum / static_cast<double>(w.frame_ms.size()), percentile(w.frame_ms, 95), mib(mem.rss_kib),
                  out.model_points);
      std::fflush(stdout);
      w = Window{{}, frame};
    }
  };
  sov::replay::ReplayOptions options;
  options.recording = rec;
  auto summary = sov::replay::run_replay(options, observer);
  if (times != nullptr) std::fclose(times);
  if (!temp.empty()) {
    std::error_code ec;
    fs::remove_all(temp, ec);
  }
  if (!summary) {
    std::cerr << "sov-bench: " << summary.error().message << "\n";
    return 1;
  }
  std::printf("\n%-12s %9s %9s %9s %9s %9s\n", "stage", "median ms", "p95 ms", "max ms", "budget ms",
              "overruns");
  for (const std::string& name : order) {
    const auto& v = stage_ms[name];
    double budget = 0;
    std::uint64_t overruns = 0;
    for (const auto& s : summary->stages) {
      if (s.name == name) {
        budget = s.budget_ms;
        overruns = s.overruns;
      }
    }
    std::printf("%-12s %9.2f %9.2f %9.2f %9.1f %9llu\n", name.c_str(), percentile(v, 50), percentile(v, 95),
                *std::max_element(v.begin(), v.end()), budget, static_cast<unsigned long long>(overruns));
  }
  double pipeline_s = 0;
  for (double v : all_frame_ms) pipeline_s += v / 1000.0;
  const auto mem = sov::bench::read_process_memory();
  std::printf("%-12s %9.2f %9.2f\n", "all stages", percentile(all_frame_ms, 50),
              percentile(all_frame_ms, 95));
  // The one stage's figures against its budget, in a line of their own (issue 4: segmentation at
  // most 10 ms a frame at 1280x720 on 2 cores).
  if (auto it = stage_ms.find(report_stage); it != stage_ms.end() && !it->second.empty()) {
    double budget = 0;
    std::uint64_t over = 0;
    for (const auto& s : summary->stages) {
      if (s.name == report_stage) budget = s.budget_ms;
    }
    for (double ms : it->second) over += ms > budget ? 1 : 0;
    const double median = percentile(it->second, 50), p95 = percentile(it->second, 95);
    std::printf("\n%s at %dx%d: median %.2f ms, p95 %.2f ms, budget %.1f ms: %s; %llu of %zu frames over\n",
                report_stage.c_str(), frame_size.width, frame_size.height, median, p95, budget,
                p95 <= budget      ? "within (p95)"
                : median <= budget ? "median within, p95 over"
                                   : "over",
                static_cast<unsigned long long>(over), it->second.size());
  }
  std::printf(
      "\nframes %zu; end to end %.2f fps (stages only), %.2f fps with PNG decoding; peak memory %.1f MiB\n\n",
      summary->frames, pipeline_s > 0 ? static_cast<double>(summary->frames) / pipeline_s : 0.0, summary->fps,
      mib(mem.peak_kib));
  return 0;
}
