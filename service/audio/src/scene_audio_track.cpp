#include "sov/audio/scene_audio_track.h"

#include <algorithm>

namespace sov::audio {

std::int64_t SceneAudioTrack::sample_of(TimestampNs t) const {
  const std::int64_t rate = engine_.config().sample_rate;
  const std::int64_t dt = t - t0_;
  // round(dt * rate / 1e9) in integers (no drift over long recordings)
  return (dt * rate + 500'000'000) / 1'000'000'000;
}

Status SceneAudioTrack::render_until(std::int64_t sample) {
  const std::size_t block = static_cast<std::size_t>(engine_.config().block_frames);
  block_.resize(2 * block);
  while (written_ < sample) {
    const auto n =
        static_cast<std::size_t>(std::min<std::int64_t>(sample - written_, static_cast<std::int64_t>(block)));
    engine_.render(block_.data(), n);
    if (auto s = sink_.write(block_.data(), n); !s) return s;
    written_ += static_cast<std::int64_t>(n);
  }
  return {};
}

Status SceneAudioTrack::add(const scene::SceneFrame& frame) {
  if (!started_) {
    started_ = true;
    t0_ = frame.t;
  }
  if (auto s = render_until(sample_of(frame.t)); !s) return s;
  engine_.submit(frame);
  return {};
}

Status SceneAudioTrack::finish(double tail_s) {
  const auto tail = static_cast<std::int64_t>(tail_s * engine_.config().sample_rate);
  if (auto s = render_until(written_ + tail); !s) return s;
  return sink_.close();
}

}  // namespace sov::audio
