// Hardware-in-the-loop: a real belt on the transport that SOV_BELT_DEVICE names (a make_transport
// spec: serial:/dev/ttyACM0, can:can0, usb:VID:PID, usb). Skips with a message when the variable is
// unset or the device is absent. With a belt: link up, a Heartbeat, and a BeltStatus or Ack back
// within the deadline (docs/belt-protocol.md 3.4: BeltStatus within 100 ms of the first Heartbeat).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <thread>

#include "sov/belt/protocol.hpp"
#include "sov/belt_link/factory.h"
#include "sov/belt_link/status.h"

namespace sov::belt_link {
namespace {

using namespace std::chrono_literals;

constexpr auto kOpenDeadline = 3s;   // USB enumeration and CDC-ACM open can take a while after plug-in
constexpr auto kReplyDeadline = 1s;  // far above the 100 ms the spec gives the belt
constexpr auto kHeartbeatPeriod = 200ms;

std::vector<std::uint8_t> heartbeat(std::uint16_t seq) {
  belt::Heartbeat hb;
  hb.host_time_ms = seq * 200u;
  hb.state = belt::HostState::kRunning;
  std::vector<std::uint8_t> out(belt::kMaxFrameSize);
  const auto r = belt::encode(seq, hb, out);
  out.resize(r.ok() ? r.value : 0);
  return out;
}

TEST(HilBelt, AnswersAHeartbeatWithStatusOrAck) {
  const char* spec = std::getenv("SOV_BELT_DEVICE");
  if (spec == nullptr || *spec == '\0')
    GTEST_SKIP() << "SOV_BELT_DEVICE is not set (e.g. serial:/dev/ttyACM0)";
  TransportConfig cfg;
  cfg.receive_timeout = 10ms;
  cfg.send_timeout = 50ms;
  auto made = make_transport(spec, cfg);
  ASSERT_TRUE(made.ok()) << made.error().message;
  Transport& t = **made;

  const auto open_until = Clock::now() + kOpenDeadline;
  while (t.state() != LinkState::kUp && Clock::now() < open_until) {
    t.service(Clock::now());
    if (t.state() != LinkState::kUp) std::this_thread::sleep_for(20ms);
  }
  if (t.state() != LinkState::kUp) {
    GTEST_SKIP() << "no belt on " << spec << ":\n" << format_status(t);
  }

  std::uint16_t seq = 1;
  auto next_heartbeat = Clock::now();
  const auto reply_until = Clock::now() + kReplyDeadline;
  std::optional<belt::Message> reply;
  while (!reply && Clock::now() < reply_until) {
    if (Clock::now() >= next_heartbeat) {
      const Status st = t.send(heartbeat(seq++), Clock::now());
      EXPECT_TRUE(st.ok()) << st.error().message;
      next_heartbeat += kHeartbeatPeriod;
    }
    t.service(Clock::now());
    while (auto f = t.receive()) {
      belt::Message m;
      if (belt::decode(*f, m).ok() &&
          (m.type == belt::MsgType::kBeltStatus || m.type == belt::MsgType::kAck)) {
        reply = m;
      }
    }
  }
  ASSERT_TRUE(reply.has_value()) << "no BeltStatus or Ack within " << kReplyDeadline.count() << " s\n"
                                 << format_status(t);
  if (reply->type == belt::MsgType::kBeltStatus) {
    EXPECT_GE(reply->status.actuator_count, 1);
    EXPECT_LE(reply->status.proto_min, belt::kVersion) << "belt firmware incompatible";
    EXPECT_GE(reply->status.proto_max, belt::kVersion) << "belt firmware incompatible";
  }
  std::cout << format_status(t);
}

}  // namespace
}  // namespace sov::belt_link
