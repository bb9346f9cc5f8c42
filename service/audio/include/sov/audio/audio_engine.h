#pragma once
// \brief The audio side of the daemon: the pipeline thread submits scene frames (encoded and their
// HRIRs looked up there), the render thread renders the newest one. Between them only a lock-free
// triple buffer of preallocated SoundScenes: render() never blocks on the pipeline, never
// allocates and never locks.

#include <atomic>
#include <cstddef>
#include <memory>

#include "sov/audio/audio_config.h"
#include "sov/audio/hrtf.h"
#include "sov/audio/scene_renderer.h"
#include "sov/audio/sound_scene.h"
#include "sov/audio/triple_buffer.h"
#include "sov/common/result.h"
#include "sov/scene/scene_frame.h"

namespace sov::audio {

class PromptPlayer;

class AudioEngine {
 public:
  /// Opens the HRTF set (config.sofa_path, or the default KEMAR one) and preallocates everything.
  static Result<std::unique_ptr<AudioEngine>> create(const AudioConfig& config);
  ~AudioEngine();

  /// Pipeline thread: encode the frame and hand it to the render thread.
  void submit(const scene::SceneFrame& frame, bool beacon_requested = false);

  /// Render thread: picks up the newest scene at the start of the call, then renders `frames`
  /// interleaved stereo samples, prompts mixed in over the ducked scene.
  void render(float* out, std::size_t frames);

  /// Spoken prompts mixed into render() (may be null: none).
  void set_prompt_player(PromptPlayer* player) { prompts_ = player; }

  /// Nanoseconds from submit() to the render call that picked the scene up (the last one).
  std::int64_t last_pickup_delay_ns() const { return pickup_delay_ns_.load(std::memory_order_relaxed); }
  const AudioConfig& config() const { return config_; }
  const HrtfSet& hrtf() const { return *hrtf_; }

 private:
  AudioEngine(const AudioConfig& config, std::unique_ptr<HrtfSet> hrtf);
  AudioConfig config_;
  std::unique_ptr<HrtfSet> hrtf_;
  std::unique_ptr<TripleBuffer<SoundScene>> handoff_;
  SceneRenderer renderer_;
  PromptPlayer* prompts_ = nullptr;
  std::atomic<std::int64_t> pickup_delay_ns_{0};
};

}  // namespace sov::audio
