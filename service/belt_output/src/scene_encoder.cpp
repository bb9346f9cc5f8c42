#include "sov/belt_output/scene_encoder.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "sov/belt/quantise.hpp"

namespace sov::belt_output {
namespace {

struct Candidate {
  belt::SceneObject object;
  double distance_m = 0;
};

/// Ahead and laterally within the walking corridor, at any distance.
bool in_corridor(const scene::SceneObject& o, const EncoderConfig& c) {
  const double nearest_side = std::abs(o.center[0]) - 0.5 * std::max(o.size[0], 0.0);
  return o.center[2] > 0 && nearest_side <= c.path_half_width_m;
}

std::uint8_t confidence_of(Health h, const EncoderConfig& c) {
  switch (h) {
    case Health::kOk: return belt::fraction_to_u8(static_cast<float>(c.confidence_ok));
    case Health::kDegraded: return belt::fraction_to_u8(static_cast<float>(c.confidence_degraded));
    case Health::kFault: return belt::fraction_to_u8(static_cast<float>(c.confidence_fault));
  }
  return 0;
}

std::uint16_t wire_id(int id) {
  return static_cast<std::uint16_t>(std::clamp(id, 0, 0xFFFF));
}

}  // namespace

belt::ObjectClass belt_class(scene::ObjectClass c) {
  switch (c) {
    case scene::ObjectClass::kObstacle: return belt::ObjectClass::kObstacle;
    case scene::ObjectClass::kWall: return belt::ObjectClass::kWall;
    case scene::ObjectClass::kNegative: return belt::ObjectClass::kHole;
  }
  return belt::ObjectClass::kUnknown;
}

double elevation_deg_of(double x, double y, double z) {
  return std::atan2(-y, std::hypot(x, z)) * 180.0 / std::numbers::pi;
}

SceneEncoder::SceneEncoder(EncoderConfig config) : config_(config) {}

std::optional<double> SceneEncoder::closing_speed_mps(int id) const {
  auto it = tracks_.find(id);
  if (it == tracks_.end()) return std::nullopt;
  return it->second.closing_mps;
}

std::optional<double> SceneEncoder::update_track(const scene::SceneObject& o, TimestampNs t,
                                                 std::unordered_map<int, Track>& next) const {
  Track track{t, o.distance_m, std::nullopt};
  auto prev = tracks_.find(o.id);
  if (prev != tracks_.end() && std::isfinite(o.distance_m)) {
    const double dt = static_cast<double>(t - prev->second.t) * 1e-9;
    if (dt > 0 && dt <= config_.max_track_gap_s) {
      const double v = (prev->second.distance_m - o.distance_m) / dt;
      const double a = config_.closing_speed_smoothing;
      track.closing_mps = prev->second.closing_mps ? a * v + (1 - a) * *prev->second.closing_mps : v;
    }
  }
  next[o.id] = track;
  return track.closing_mps;
}

belt::SceneFrame SceneEncoder::encode(const scene::SceneFrame& frame) {
  belt::SceneFrame out;
  out.capture_time_us = frame.t > 0 ? static_cast<std::uint64_t>(frame.t / 1000) : 0;
  out.age_ms = 0;
  out.mode = config_.mode;
  if (frame.health != Health::kOk) out.alerts |= belt::kAlertSensorDegraded;
  if (!frame.free_space || !(frame.free_space->depth_m >= config_.min_free_depth_m)) {
    out.alerts |= belt::kAlertPathBlocked;
  }
  if (frame.free_space) {
    out.free_azimuth_cdeg = belt::azimuth_to_cdeg(static_cast<float>(frame.free_space->azimuth_deg));
    out.free_distance_mm = belt::distance_to_mm(static_cast<float>(frame.free_space->depth_m));
  }

  std::unordered_map<int, Track> next_tracks;
  std::vector<Candidate> candidates;
  candidates.reserve(frame.objects.size());
  const std::uint8_t confidence = confidence_of(frame.health, config_);
  for (const scene::SceneObject& o : frame.objects) {
    const std::optional<double> closing = update_track(o, frame.t, next_tracks);
    const bool negative = o.object_class == scene::ObjectClass::kNegative;
    if (in_corridor(o, config_)) {
      const bool near = o.distance_m <= config_.alert_distance_m;
      if (near && negative) out.alerts |= belt::kAlertDropAhead;
      if (near && o.head_height) out.alerts |= belt::kAlertHeadHeight;
      auto ttc = time_to_contact_s(o.distance_m, closing);
      // Moving objects only: a static one ahead is conveyed by its distance and urgency already.
      if (o.dynamic && ttc && *ttc < config_.approach_ttc_s) out.alerts |= belt::kAlertApproaching;
    }
    belt::SceneObject b;
    b.id = wire_id(o.id);
    b.cls = belt_class(o.object_class);
    b.flags = static_cast<std::uint8_t>((o.dynamic ? belt::kObjDynamic : 0) |
                                        (o.head_height ? belt::kObjHeadHeight : 0) |
                                        (negative ? belt::kObjNegative : 0));
    b.azimuth_cdeg =
        belt::azimuth_to_cdeg(static_cast<float>(scene::azimuth_deg_of(o.center[0], o.center[2])));
    b.elevation_cdeg =
        belt::elevation_to_cdeg(static_cast<float>(elevation_deg_of(o.center[0], o.center[1], o.center[2])));
    b.distance_mm = belt::distance_to_mm(static_cast<float>(o.distance_m));
    b.width_mm = belt::size_to_mm(static_cast<float>(o.size[0]));
    b.height_mm = belt::size_to_mm(static_cast<float>(o.size[1]));
    b.urgency = belt::fraction_to_u8(
        static_cast<float>(urgency({o.distance_m, closing, o.object_class, o.head_height}, config_.urgency)));
    b.confidence = confidence;
    candidates.push_back({b, std::isfinite(o.distance_m) ? o.distance_m : 1e9});
  }
  tracks_ = std::move(next_tracks);

  // Most urgent first; ties: nearer first, then by id, so the order is deterministic.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    if (a.object.urgency != b.object.urgency) return a.object.urgency > b.object.urgency;
    if (a.distance_m != b.distance_m) return a.distance_m < b.distance_m;
    return a.object.id < b.object.id;
  });
  const std::size_t n = std::min(candidates.size(), belt::kMaxObjects);
  for (std::size_t i = 0; i < n; ++i) out.objects[i] = candidates[i].object;
  out.object_count = static_cast<std::uint8_t>(n);
  return out;
}

}  // namespace sov::belt_output
