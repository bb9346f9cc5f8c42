#pragma once
// Builders of host -> belt wire bytes for the firmware tests (made with sov_belt_protocol).

#include <cstdint>
#include <vector>

#include "sov/belt/cobs.hpp"
#include "sov/belt/crc16.hpp"
#include "sov/belt/protocol.hpp"

namespace sov::belt::fw::test {

template <typename Body>
std::vector<std::uint8_t> frame_of(std::uint16_t seq, const Body& body) {
  std::vector<std::uint8_t> f(kMaxFrameSize);
  const Result<std::size_t> r = encode(seq, body, f);
  f.resize(r.ok() ? r.value : 0);
  return f;
}

/// \brief Rewrites the CRC after a test edited the frame, so only the edit is wrong.
inline std::vector<std::uint8_t> with_crc(std::vector<std::uint8_t> f) {
  const std::uint16_t crc = crc16(std::span(f).first(f.size() - kCrcSize));
  f[f.size() - 2] = static_cast<std::uint8_t>(crc);
  f[f.size() - 1] = static_cast<std::uint8_t>(crc >> 8);
  return f;
}

inline std::vector<std::uint8_t> serial_of(const std::vector<std::uint8_t>& frame) {
  std::vector<std::uint8_t> w(kMaxSerialFrameSize);
  const Result<std::size_t> r = serial_encode(frame, w);
  w.resize(r.ok() ? r.value : 0);
  return w;
}

template <typename Body>
std::vector<std::uint8_t> serial_msg(std::uint16_t seq, const Body& body) {
  return serial_of(frame_of(seq, body));
}

/// A scene with one obstacle.
inline SceneFrame one_object(std::int16_t azimuth_cdeg, std::uint16_t distance_mm, std::uint8_t urgency = 0) {
  SceneFrame s;
  s.mode = Mode::kWalk;
  s.object_count = 1;
  s.objects[0].id = 1;
  s.objects[0].cls = ObjectClass::kObstacle;
  s.objects[0].azimuth_cdeg = azimuth_cdeg;
  s.objects[0].distance_mm = distance_mm;
  s.objects[0].urgency = urgency;
  s.objects[0].confidence = 255;
  return s;
}

inline Heartbeat running() {
  Heartbeat h;
  h.state = HostState::kRunning;
  return h;
}

}  // namespace sov::belt::fw::test
