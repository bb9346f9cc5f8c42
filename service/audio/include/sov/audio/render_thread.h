#pragma once
// \brief The real-time render loop: engine.render() one block, sink.write() it, again, on its own
// thread (SCHED_FIFO when permitted). It waits only on the device, never on the pipeline.
// Scene-to-sound latency = the time the newest scene waited for a render call + what the device
// still had queued before it.

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "sov/audio/audio_engine.h"
#include "sov/audio/audio_sink.h"

namespace sov::audio {

struct RenderStats {
  std::uint64_t blocks = 0;
  std::uint64_t underruns = 0;
  double last_latency_ms = 0;  ///< scene-to-sound of the last scene picked up
  double max_latency_ms = 0;
  bool sink_failed = false;
};

class RenderThread {
 public:
  RenderThread(AudioEngine& engine, AudioSink& sink);
  ~RenderThread();  ///< stops
  void start();
  void stop();
  RenderStats stats() const;

 private:
  void run();
  AudioEngine& engine_;
  AudioSink& sink_;
  std::vector<float> block_;  ///< allocated here, before the thread runs
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> blocks_{0};
  std::atomic<std::uint64_t> underruns_{0};
  std::atomic<double> last_latency_ms_{0};
  std::atomic<double> max_latency_ms_{0};
  std::atomic<bool> sink_failed_{false};
};

}  // namespace sov::audio
