#pragma once
// \brief Scene frame -> the few sources that are heard, most urgent first (alerts, then nearest).

#include "sov/audio/audio_config.h"
#include "sov/audio/sound_scene.h"
#include "sov/scene/scene_frame.h"

namespace sov::audio {

/// Fills out.sources/out.count (not the HRIRs, not the timestamps). Alerts (negative obstacles and
/// head-height objects within alert_max_distance_m) come first and are the only object sources
/// while there are any; then objects by distance, at most config.max_sources; the free-direction
/// beacon last when continuous or requested.
void encode_scene(const scene::SceneFrame& frame, const AudioConfig& config, bool beacon_requested,
                  SoundScene& out);

/// The sound kind of a scene object (head height and dynamic override the class).
SoundKind sound_kind_of(const scene::SceneObject& object);

/// Distance -> linear loudness and pulse rate (AudioConfig's near/far mapping).
double distance_gain(const AudioConfig& config, double distance_m);
double distance_pulse_hz(const AudioConfig& config, double distance_m);

}  // namespace sov::audio
