#pragma once
// Helpers for the audio tests: scenes with objects in given directions, rendering to buffers.

#include <cmath>
#include <vector>

#include "sov/audio/audio_engine.h"
#include "sov/audio/prompt_player.h"
#include "sov/audio/scene_audio_track.h"
#include "sov/scene/scene_frame.h"

namespace sov::audio::testing {

/// An object at azimuth (deg, + right), elevation 0, distance d.
inline scene::SceneObject object_at(int id, double azimuth_deg, double distance_m,
                                    scene::ObjectClass c = scene::ObjectClass::kObstacle) {
  scene::SceneObject o;
  o.id = id;
  o.object_class = c;
  const double a = azimuth_deg * M_PI / 180.0;
  o.center[0] = distance_m * std::sin(a);
  o.center[1] = 0;
  o.center[2] = distance_m * std::cos(a);
  o.distance_m = distance_m;
  o.azimuth_deg = azimuth_deg;
  return o;
}

inline scene::SceneFrame frame_at(TimestampNs t, std::vector<scene::SceneObject> objects) {
  scene::SceneFrame f;
  f.t = t;
  f.objects = std::move(objects);
  return f;
}

/// Renders `frames` samples (interleaved stereo) from the engine as it is.
inline std::vector<float> render(AudioEngine& engine, std::size_t frames) {
  std::vector<float> out(2 * frames);
  const std::size_t block = static_cast<std::size_t>(engine.config().block_frames);
  for (std::size_t done = 0; done < frames; done += block) {
    engine.render(out.data() + 2 * done, std::min(block, frames - done));
  }
  return out;
}

inline double rms(const std::vector<float>& x, int channel, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += double(x[2 * i + channel]) * x[2 * i + channel];
  return std::sqrt(s / static_cast<double>(to - from));
}

/// An engine with the fake voice's prompts mixed in.
struct SpeakingEngine {
  std::unique_ptr<AudioEngine> engine;
  std::unique_ptr<SpeechSynth> synth;
  std::unique_ptr<PromptPlayer> prompts;
};

inline Result<SpeakingEngine> speaking_engine(const AudioConfig& c, float prompt_gain) {
  SpeakingEngine e;
  auto engine = AudioEngine::create(c);
  if (!engine) return engine.error();
  auto synth = make_speech_synth("fake");
  if (!synth) return synth.error();
  auto prompts = PromptPlayer::create(**synth, c.sample_rate, prompt_gain);
  if (!prompts) return prompts.error();
  e.engine = std::move(*engine);
  e.synth = std::move(*synth);
  e.prompts = std::move(*prompts);
  e.engine->set_prompt_player(e.prompts.get());
  return e;
}

}  // namespace sov::audio::testing
