#include "sov/audio/scene_encoder.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace sov::audio {

namespace {

/// 0 at near_m, 1 at far_m and beyond.
double far_share(const AudioConfig& c, double d) {
  if (c.far_m <= c.near_m) return 0;
  return std::clamp((d - c.near_m) / (c.far_m - c.near_m), 0.0, 1.0);
}

bool is_alert(const AudioConfig& c, const scene::SceneObject& o) {
  return (o.object_class == scene::ObjectClass::kNegative || o.head_height) &&
         o.distance_m <= c.alert_max_distance_m;
}

SoundSource source_of(const AudioConfig& c, const scene::SceneObject& o, bool alert) {
  SoundSource s;
  s.key = o.id;
  s.kind = alert ? SoundKind::kAlert : sound_kind_of(o);
  s.direction = direction_of(o.center);
  s.distance_m = o.distance_m;
  const Timbre& timbre = c.sound_set[static_cast<std::size_t>(s.kind)];
  s.gain = timbre.gain * (alert ? 1.0 : distance_gain(c, o.distance_m));
  // Scanning says distance by when the object sounds; pulses would cut its short ping.
  const bool scanning = c.mode == EncodingMode::kScanning;
  s.pulse_hz = (alert || scanning) ? 0.0 : distance_pulse_hz(c, o.distance_m);
  s.alert = alert;
  s.scanned = !alert;
  return s;
}

}  // namespace

SoundKind sound_kind_of(const scene::SceneObject& o) {
  if (o.head_height) return SoundKind::kHeadHeight;
  if (o.dynamic) return SoundKind::kDynamic;
  switch (o.object_class) {
    case scene::ObjectClass::kWall: return SoundKind::kWall;
    case scene::ObjectClass::kNegative: return SoundKind::kNegative;
    case scene::ObjectClass::kObstacle: break;
  }
  return SoundKind::kObstacle;
}

double distance_gain(const AudioConfig& c, double d) {
  // Linear in dB from 1 at near_m to far_gain at far_m.
  const double far_db = 20.0 * std::log10(std::max(c.far_gain, 1e-4));
  return std::pow(10.0, far_share(c, d) * far_db / 20.0);
}

double distance_pulse_hz(const AudioConfig& c, double d) {
  return c.near_pulse_hz + far_share(c, d) * (c.far_pulse_hz - c.near_pulse_hz);
}

void encode_scene(const scene::SceneFrame& frame, const AudioConfig& c, bool beacon_requested,
                  SoundScene& out) {
  out.count = 0;
  const std::size_t object_cap = std::min(c.max_sources, kMaxSceneSources - 1);
  // Candidates by urgency: alerts first, then the nearest. Indices only: no copies of objects.
  std::array<std::size_t, kMaxSceneSources> best{};
  std::size_t n_best = 0;
  const auto more_urgent = [&](std::size_t a, std::size_t b) {
    const auto& oa = frame.objects[a];
    const auto& ob = frame.objects[b];
    const bool aa = is_alert(c, oa), ab = is_alert(c, ob);
    if (aa != ab) return aa;
    return oa.distance_m < ob.distance_m;
  };
  bool any_alert = false;
  for (const auto& o : frame.objects) any_alert = any_alert || is_alert(c, o);
  for (std::size_t i = 0; i < frame.objects.size(); ++i) {
    if (any_alert && !is_alert(c, frame.objects[i])) continue;  // alerts pre-empt the rest
    if (!(frame.objects[i].distance_m > 0)) continue;
    // Insertion into the sorted top list.
    std::size_t pos = n_best;
    while (pos > 0 && more_urgent(i, best[pos - 1])) --pos;
    if (pos >= object_cap) continue;
    const std::size_t last = std::min(n_best, object_cap - 1);
    for (std::size_t k = last; k > pos; --k) best[k] = best[k - 1];
    best[pos] = i;
    n_best = std::min(n_best + 1, object_cap);
  }
  for (std::size_t k = 0; k < n_best; ++k) {
    const auto& o = frame.objects[best[k]];
    out.sources[out.count++] = source_of(c, o, is_alert(c, o));
  }
  if ((c.beacon_continuous || beacon_requested) && frame.free_space && !any_alert) {
    SoundSource s;
    s.key = kBeaconKey;
    s.kind = SoundKind::kBeacon;
    s.direction = {frame.free_space->azimuth_deg, 0.0};
    s.distance_m = frame.free_space->depth_m;
    s.gain = c.sound_set[static_cast<std::size_t>(SoundKind::kBeacon)].gain;
    s.pulse_hz = c.beacon_pulse_hz;
    s.scanned = false;
    out.sources[out.count++] = s;
  }
}

}  // namespace sov::audio
