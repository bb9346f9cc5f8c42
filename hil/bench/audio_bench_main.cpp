// sov-audio-bench: audio rendering CPU time as a share of one core, for N spatialised sources
// (default 8) moving a little every scene frame (30 Hz), so that every frame crossfades filters.
// Measures the render thread's work only (AudioEngine::render; the pipeline side's encode + HRIR
// lookups separately). Optionally plays into an ALSA device and reports the scene-to-sound latency.
// A benchmark: it asserts nothing.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>
#include <vector>

#include "sov/audio/audio_engine.h"
#include "sov/audio/audio_sink.h"
#include "sov/audio/render_thread.h"
#include "sov/common/cli.h"

namespace {

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

sov::scene::SceneFrame scene_at(int frame, int sources) {
  sov::scene::SceneFrame f;
  f.t = frame * 33'333'333LL;
  for (int i = 0; i < sources; ++i) {
    sov::scene::SceneObject o;
    o.id = i + 1;
    const double az = (-70.0 + 140.0 * i / std::max(1, sources - 1) + 0.5 * frame) * M_PI / 180.0;
    const double d = 1.0 + 0.6 * i;
    o.center[0] = d * std::sin(az);
    o.center[2] = d * std::cos(az);
    o.distance_m = d;
    o.azimuth_deg = az * 180.0 / M_PI;
    f.objects.push_back(o);
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  sov::cli::Parser p("sov-audio-bench", "[options]",
                     "Audio rendering CPU time as a share of one core (target: <= 10 % for 8 sources).");
  p.add_option("--sources", "N", "spatialised sources (default 8)");
  p.add_option("--seconds", "S", "audio to render (default 20)");
  p.add_option("--alsa", "DEVICE", "also play 2 s into this ALSA device and report the latency");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  auto sources = p.int_value("--sources", 1, 9);
  auto seconds = p.int_value("--seconds", 1, 3600);
  if (!sources || !seconds) {
    std::cerr << (sources ? seconds.error().message : sources.error().message) << "\n";
    return 2;
  }
  const int n = sources->value_or(8);
  const int secs = seconds->value_or(20);

  sov::audio::AudioConfig config;
  config.max_sources = static_cast<std::size_t>(n);
  auto engine = sov::audio::AudioEngine::create(config);
  if (!engine) {
    std::cerr << "sov-audio-bench: " << engine.error().message << "\n";
    return 1;
  }
  const std::size_t block = static_cast<std::size_t>(config.block_frames);
  std::vector<float> out(2 * block);
  const std::size_t blocks =
      static_cast<std::size_t>(secs) * static_cast<std::size_t>(config.sample_rate) / block;
  const std::size_t blocks_per_frame = static_cast<std::size_t>(config.sample_rate) / 30 / block;
  double render_s = 0, submit_s = 0;
  float peak = 0;
  int frame = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    if (b % blocks_per_frame == 0) {
      const auto f = scene_at(frame++, n);
      const double t0 = thread_cpu_s();
      (*engine)->submit(f);
      submit_s += thread_cpu_s() - t0;
    }
    const double t0 = thread_cpu_s();
    (*engine)->render(out.data(), block);
    render_s += thread_cpu_s() - t0;
    for (float v : out) peak = std::max(peak, std::abs(v));
  }
  std::printf("sources %d, %d s of 48 kHz stereo audio, block %zu frames, HRIR %d taps (file %d)\n", n, secs,
              block, (*engine)->hrtf().taps(), (*engine)->hrtf().file_taps());
  std::printf("render thread: %.3f s CPU = %.2f %% of one core\n", render_s, 100.0 * render_s / secs);
  std::printf("peak sample %.3f (full scale 1)\n", peak);
  std::printf("pipeline side (encode + HRIR lookup, %d frames): %.3f ms a frame\n", frame,
              1000.0 * submit_s / frame);

  if (auto dev = p.value("--alsa")) {
    auto sink = sov::audio::make_audio_sink("alsa:" + *dev, config.sample_rate);
    if (!sink) {
      std::cerr << "sov-audio-bench: " << sink.error().message << "\n";
      return 1;
    }
    sov::audio::RenderThread thread(**engine, **sink);
    thread.start();
    for (int i = 0; i < 60; ++i) {
      (*engine)->submit(scene_at(frame++, n));
      std::this_thread::sleep_for(std::chrono::milliseconds(33));
    }
    thread.stop();
    const auto s = thread.stats();
    std::printf("alsa %s: %llu blocks, %llu underruns, scene-to-sound latency last %.1f ms, max %.1f ms\n",
                dev->c_str(), static_cast<unsigned long long>(s.blocks),
                static_cast<unsigned long long>(s.underruns), s.last_latency_ms, s.max_latency_ms);
  }
  return 0;
}
