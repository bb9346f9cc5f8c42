// sov-bench-belt-output: the belt link's encode-and-send path on scene frames (a recording's
// gt/objects.jsonl or a replay's scene log: the same layout, FORMATS.md "Scene frame"), replayed at
// their capture times through SceneEncoder and BeltLink into a NullTransport (no belt). Prints the
// encode-and-send latency per scene (encode + submit + service, wall clock), the bytes per frame, the
// frames per second of replay time and what that costs on serial, classic CAN at 500 kbit/s and USB
// (docs/belt-protocol.md section 8). A benchmark, not a test: it asserts nothing.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "sov/belt_output/belt_link.h"
#include "sov/belt_output/null_transport.h"
#include "sov/belt_output/scene_encoder.h"
#include "sov/belt_output/wire_cost.h"
#include "sov/common/cli.h"
#include "sov/eval/percentile.h"
#include "sov/scene/scene_file.h"

namespace {

using sov::belt_output::Clock;
using sov::eval::percentile;

struct Totals {
  std::vector<double> latency_us;   // per scene submitted
  std::vector<double> scene_bytes;  // per scene sent
  std::vector<double> scene_objects;
  std::size_t frames = 0, scenes = 0, frame_bytes = 0, serial_bytes = 0, can_bits = 0, usb_packets = 0;
  std::size_t max_scene_bytes = 0, max_scene_can_bits = 0;
  double span_s = 0;
};

void run(const std::vector<sov::scene::SceneFrame>& frames, double rate_hz, Totals& totals) {
  if (frames.empty()) return;
  sov::belt_output::BeltLinkConfig config;
  config.scene_rate_hz = rate_hz;
  sov::belt_output::SceneEncoder encoder;
  sov::belt_output::BeltLink link(std::make_unique<sov::belt_output::NullTransport>(), config);
  link.set_sent_observer([&](const sov::belt_output::SentFrame& f) {
    const sov::belt_output::WireCost c = sov::belt_output::wire_cost(f.bytes.size());
    ++totals.frames;
    totals.frame_bytes += c.frame_bytes;
    totals.serial_bytes += c.serial_bytes;
    totals.can_bits += c.can_bits;
    totals.usb_packets += c.usb_fs_packets;
    if (f.type != sov::belt::MsgType::kScene) return;
    ++totals.scenes;
    totals.scene_bytes.push_back(static_cast<double>(c.frame_bytes));
    totals.scene_objects.push_back(f.object_count);
    totals.max_scene_bytes = std::max(totals.max_scene_bytes, c.frame_bytes);
    totals.max_scene_can_bits = std::max(totals.max_scene_can_bits, c.can_bits);
  });
  for (const sov::scene::SceneFrame& f : frames) {
    const Clock::time_point t{std::chrono::nanoseconds(f.t)};
    link.advance_to(t);  // heartbeats and retries due before this capture, outside the timing
    const auto start = std::chrono::steady_clock::now();
    link.submit(encoder.encode(f), t);
    link.service(t);
    totals.latency_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  }
  // n frames cover n frame intervals of capture time.
  const double first_to_last_s = static_cast<double>(frames.back().t - frames.front().t) * 1e-9;
  const double n = static_cast<double>(frames.size());
  if (frames.size() > 1) totals.span_s += first_to_last_s * n / (n - 1);
}

/// A worst case: `count` frames at 15 Hz, each with 40 obstacles (more than a SceneFrame carries).
std::vector<sov::scene::SceneFrame> full_scenes(std::size_t count) {
  std::vector<sov::scene::SceneFrame> frames(count);
  for (std::size_t i = 0; i < count; ++i) {
    sov::scene::SceneFrame& f = frames[i];
    f.t = 1'000'000'000LL + static_cast<std::int64_t>(i) * 1'000'000'000LL / 15;
    f.frame = static_cast<std::int64_t>(i);
    f.free_space = sov::scene::FreeSpace{5.0, 3.0, 1.0};
    for (int k = 0; k < 40; ++k) {
      sov::scene::SceneObject o;
      o.id = k + 1;
      o.center[0] = -2.0 + 0.1 * k;
      o.center[1] = 0.5;
      o.center[2] = 1.0 + 0.1 * k - 0.01 * static_cast<double>(i % 10);
      o.size[0] = o.size[1] = o.size[2] = 0.3;
      o.distance_m = o.center[2];
      o.azimuth_deg = sov::scene::azimuth_deg_of(o.center[0], o.center[2]);
      f.objects.push_back(o);
    }
  }
  return frames;
}

}  // namespace

int main(int argc, char** argv) {
  sov::cli::Parser p("sov-bench-belt-output", "SCENES.jsonl... [options]",
                     "Encodes and sends scene frames through the belt link at their capture times and\n"
                     "prints the latency per frame, bytes per frame, frames per second and bus loads.");
  p.set_positionals("SCENES.jsonl (gt/objects.jsonl of a recording, or a scene log)", 0, 1000);
  p.add_option("--full", "N", "instead of files: N synthetic frames of 40 objects each (the worst case)");
  p.add_option("--rate", "HZ", "scene rate limit (default 15)");
  p.add_option("--repeat", "N", "replay every file N times, for steadier latency figures (default 1)");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  auto rate = p.double_value("--rate", 0.1, 1000);
  auto repeat = p.int_value("--repeat", 1, 100000);
  auto full = p.int_value("--full", 2, 1000000);
  for (const auto* r : {&repeat, &full}) {
    if (!*r) {
      std::fprintf(stderr, "%s\n", r->error().message.c_str());
      return sov::cli::kUsageExit;
    }
  }
  if (!rate) {
    std::fprintf(stderr, "%s\n", rate.error().message.c_str());
    return sov::cli::kUsageExit;
  }
  if (p.positionals().empty() == !full->has_value()) {
    std::fprintf(stderr, "sov-bench-belt-output: give scene files or --full N\n");
    return sov::cli::kUsageExit;
  }
  const double rate_hz = rate->value_or(15.0);
  Totals totals;
  if (*full) {
    const auto frames = full_scenes(static_cast<std::size_t>(**full));
    for (std::int64_t i = 0; i < repeat->value_or(1); ++i) run(frames, rate_hz, totals);
  }
  for (const std::string& path : p.positionals()) {
    auto frames = sov::scene::read_scene_file(path);
    if (!frames) {
      std::fprintf(stderr, "sov-bench-belt-output: %s\n", frames.error().message.c_str());
      return sov::cli::kUsageExit;
    }
    for (std::int64_t i = 0; i < repeat->value_or(1); ++i) run(*frames, rate_hz, totals);
  }
  if (totals.latency_us.empty() || totals.span_s <= 0) {
    std::fprintf(stderr, "sov-bench-belt-output: no scenes\n");
    return 1;
  }
  const double fps = static_cast<double>(totals.frames) / totals.span_s;
  const double scene_fps = static_cast<double>(totals.scenes) / totals.span_s;
  const double can_bps = static_cast<double>(totals.can_bits) / totals.span_s;
  std::printf("scenes submitted %zu, frames sent %zu (scenes %zu) over %.2f s of capture time\n",
              totals.latency_us.size(), totals.frames, totals.scenes, totals.span_s);
  std::printf("encode-and-send latency per scene: median %.2f us  p95 %.2f us  max %.2f us\n",
              percentile(totals.latency_us, 50), percentile(totals.latency_us, 95),
              *std::max_element(totals.latency_us.begin(), totals.latency_us.end()));
  std::printf("objects per scene: median %.0f  max %.0f\n", percentile(totals.scene_objects, 50),
              *std::max_element(totals.scene_objects.begin(), totals.scene_objects.end()));
  std::printf("scene frame bytes: median %.0f  max %zu (full scene: 539)\n",
              percentile(totals.scene_bytes, 50), totals.max_scene_bytes);
  std::printf("frames per second: %.2f (scenes %.2f, heartbeats and configs %.2f)\n", fps, scene_fps,
              fps - scene_fps);
  std::printf("serial (COBS): %.0f bit/s with 8N1 framing\n",
              static_cast<double>(totals.serial_bytes) * 10.0 / totals.span_s);
  std::printf(
      "classic CAN 500 kbit/s, worst-case stuffing: %.0f bit/s = %.2f %% load (spec's full-scene "
      "budget 158520 bit/s = 31.7 %%); largest scene %zu bits\n",
      can_bps, 100.0 * can_bps / 500000.0, totals.max_scene_can_bits);
  std::printf("USB full speed: %.1f packets/s\n", static_cast<double>(totals.usb_packets) / totals.span_s);
  return 0;
}
