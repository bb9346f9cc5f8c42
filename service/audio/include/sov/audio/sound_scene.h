#pragma once
// \brief What the render thread plays: a fixed-capacity list of spatialised sources with their
// HRIRs already looked up, so that it can be handed over without allocating.

#include <array>
#include <cstddef>
#include <cstdint>

#include "sov/audio/audio_config.h"
#include "sov/audio/hrtf.h"
#include "sov/common/time.h"

namespace sov::audio {

/// Sources of one scene at most: the configured ones, plus the beacon, plus alerts.
inline constexpr std::size_t kMaxSceneSources = 10;
inline constexpr std::int64_t kBeaconKey = -1;

struct SoundSource {
  std::int64_t key = 0;  ///< the scene object's id (kBeaconKey for the beacon): keeps a voice continuous
  SoundKind kind = SoundKind::kObstacle;
  Direction direction;
  double distance_m = 0;
  double gain = 0;      ///< linear, distance and timbre folded in
  double pulse_hz = 0;  ///< 0: steady
  bool alert = false;   ///< pre-empts the other sources while it sounds
  bool scanned = true;  ///< in scanning mode, sounds only when the sphere reaches distance_m
};

struct SoundScene {
  TimestampNs t = 0;             ///< the scene frame's capture time
  TimestampNs published_ns = 0;  ///< monotonic time of the hand-off (scene-to-sound latency)
  std::size_t count = 0;
  std::array<SoundSource, kMaxSceneSources> sources{};
  std::array<HrirPair, kMaxSceneSources> hrirs{};
};

}  // namespace sov::audio
