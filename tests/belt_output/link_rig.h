#pragma once
// A BeltLink on drivers/belt's FakeTransport, for the belt_output tests: every frame the link sends
// is kept with its send time and decoded; frames "from the belt" are encoded and injected.

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "sov/belt/protocol.hpp"
#include "sov/belt_link/fake_transport.h"
#include "sov/belt_output/belt_link.h"

namespace sov::belt_output::testing {

struct Sent {
  Clock::time_point at;
  std::vector<std::uint8_t> bytes;
  belt::Message message;
};

class LinkRig {
 public:
  explicit LinkRig(BeltLinkConfig config = {}) {
    auto t = std::make_unique<belt_link::FakeTransport>();
    fake = t.get();
    link = std::make_unique<BeltLink>(std::move(t), config);
    link->set_sent_observer([this](const SentFrame& f) {
      Sent s{f.sent, std::vector<std::uint8_t>(f.bytes.begin(), f.bytes.end()), {}};
      EXPECT_TRUE(belt::decode(s.bytes, s.message).ok());
      sent.push_back(std::move(s));
    });
  }

  /// The frames sent of one type, in order.
  std::vector<const Sent*> of(belt::MsgType t) const {
    std::vector<const Sent*> v;
    for (const Sent& s : sent) {
      if (s.message.type == t) v.push_back(&s);
    }
    return v;
  }

  /// A frame the belt sends, as the transport would deliver it.
  template <typename Body>
  void from_belt(std::uint16_t seq, const Body& body) {
    std::vector<std::uint8_t> buf(belt::kMaxFrameSize);
    const auto n = belt::encode(seq, body, buf);
    ASSERT_TRUE(n.ok());
    buf.resize(n.value);
    fake->inject(buf);
  }

  belt_link::FakeTransport* fake = nullptr;
  std::unique_ptr<BeltLink> link;
  std::vector<Sent> sent;
};

/// The BeltStatus of docs/belt-protocol.md 7.4: fw 1.2.772, 16 actuators from -180 deg every
/// 22.5 deg, actuators 0 and 2 faulted, 31.5 degC, 3900 mV, 80 %, link_ok, 1 CRC error, 2 rejected.
inline belt::BeltStatus spec_belt_status() {
  belt::BeltStatus st;
  st.fw_major = 1;
  st.fw_minor = 2;
  st.fw_patch = 772;
  st.actuator_count = 16;
  st.first_azimuth_cdeg = -18000;
  st.spacing_cdeg = 2250;
  st.motor_faults = 0x5;
  st.temperature_ddegc = 315;
  st.battery_mv = 3900;
  st.battery_percent = 80;
  st.flags = belt::kBeltLinkOk;
  st.rx_crc_errors = 1;
  st.rx_rejected = 2;
  return st;
}

}  // namespace sov::belt_output::testing
