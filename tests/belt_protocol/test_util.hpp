// Shared helpers for the belt protocol tests: seeded random messages and encoding into vectors.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "sov/belt/protocol.hpp"

namespace sov::belt::test {

using Bytes = std::vector<std::uint8_t>;

inline SceneFrame random_scene(std::mt19937& rng, std::size_t n) {
  auto u = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  SceneFrame s;
  s.capture_time_us = (static_cast<std::uint64_t>(rng()) << 32) | rng();
  s.age_ms = static_cast<std::uint16_t>(u(0, 0xFFFF));
  s.mode = static_cast<Mode>(u(0, kModeMax));
  s.alerts = static_cast<std::uint8_t>(u(0, kAlertsMask));
  s.free_azimuth_cdeg = static_cast<std::int16_t>(u(kAzimuthMinCdeg, kAzimuthMaxCdeg));
  s.free_distance_mm = static_cast<std::uint16_t>(u(0, 0xFFFF));
  s.object_count = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    SceneObject& o = s.objects[i];
    o.id = static_cast<std::uint16_t>(u(0, 0xFFFF));
    o.cls = static_cast<ObjectClass>(u(0, 255));
    o.flags = static_cast<std::uint8_t>(u(0, kObjFlagsMask));
    o.azimuth_cdeg = static_cast<std::int16_t>(u(kAzimuthMinCdeg, kAzimuthMaxCdeg));
    o.elevation_cdeg = static_cast<std::int16_t>(u(kElevationMinCdeg, kElevationMaxCdeg));
    o.distance_mm = static_cast<std::uint16_t>(u(0, 0xFFFF));
    o.width_mm = static_cast<std::uint16_t>(u(0, 0xFFFF));
    o.height_mm = static_cast<std::uint16_t>(u(0, 0xFFFF));
    o.urgency = static_cast<std::uint8_t>(u(0, 255));
    o.confidence = static_cast<std::uint8_t>(u(0, 255));
  }
  return s;
}

template <typename Body>
Bytes encode_vec(std::uint16_t seq, const Body& body) {
  Bytes out(kMaxFrameSize);
  const Result<std::size_t> r = encode(seq, body, out);
  out.resize(r.ok() ? r.value : 0);
  return out;
}

inline Bytes heartbeat_frame(std::uint16_t seq) {
  Heartbeat hb;
  hb.host_time_ms = 1000u * seq;
  hb.state = HostState::kRunning;
  return encode_vec(seq, hb);
}

}  // namespace sov::belt::test
