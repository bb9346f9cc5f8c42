// Shared helpers for the belt transport tests: frames the belt sends, and servicing until one arrives.
#pragma once

#include <optional>

#include "../belt_protocol/test_util.hpp"
#include "sov/belt_link/transport.h"

namespace sov::belt_link::test {

using belt::test::Bytes;
using belt::test::heartbeat_frame;

/// A BeltStatus frame (what the belt sends periodically and after a Heartbeat).
inline Bytes status_frame(std::uint16_t seq) {
  belt::BeltStatus st;
  st.fw_major = 1;
  st.actuator_count = 16;
  st.battery_mv = 3900;
  return belt::test::encode_vec(seq, st);
}

/// Services `t` until a frame arrives, at most `tries` times (each waits up to receive_timeout).
inline std::optional<Bytes> receive_within(Transport& t, int tries = 10) {
  for (int i = 0; i < tries; ++i) {
    t.service(Clock::now());
    if (auto f = t.receive()) return f;
  }
  return std::nullopt;
}

}  // namespace sov::belt_link::test
