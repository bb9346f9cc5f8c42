// The state machine every backend shares, driven through a scripted backend: open failures back off
// with a doubling delay, a vanished device and repeated transfer errors drop the link, counters add up.
#include <gtest/gtest.h>

#include "../belt_protocol/test_util.hpp"
#include "sov/belt_link/link_transport.h"
#include "sov/belt_link/status.h"

namespace sov::belt_link {
namespace {

using namespace std::chrono_literals;
using belt::test::heartbeat_frame;

class ScriptedTransport final : public LinkTransport {
 public:
  explicit ScriptedTransport(const TransportConfig& c) : LinkTransport(c) {}
  ~ScriptedTransport() override { close_link(); }
  [[nodiscard]] std::string describe() const override { return "scripted"; }

  bool open_ok = true;
  IoStatus read_result = IoStatus::kOk;
  IoStatus write_result = IoStatus::kOk;
  std::vector<belt::test::Bytes> to_deliver;
  int opens = 0, closes = 0;
  bool arrived = false;

 protected:
  Status open_link() override {
    ++opens;
    if (open_ok) return {};
    return make_error(ErrorCode::kNotFound, "no device");
  }
  void close_link() override { ++closes; }
  IoStatus poll_link(Clock::time_point) override {
    for (const auto& f : to_deliver) deliver(f);
    to_deliver.clear();
    return read_result;
  }
  IoStatus write_frame(std::span<const std::uint8_t>, Clock::time_point) override { return write_result; }
  bool device_arrived() override { return std::exchange(arrived, false); }
};

TransportConfig config() {
  TransportConfig c;
  c.backoff_min = 100ms;
  c.backoff_max = 400ms;
  c.max_consecutive_errors = 3;
  return c;
}

TEST(LinkTransport, OpensOnFirstServiceAndSends) {
  ScriptedTransport t(config());
  const auto t0 = Clock::time_point{} + 1s;
  EXPECT_EQ(t.state(), LinkState::kClosed);
  t.service(t0);
  EXPECT_EQ(t.state(), LinkState::kUp);
  EXPECT_TRUE(t.send(heartbeat_frame(1), t0).ok());
  EXPECT_EQ(t.counters().frames_sent, 1u);
  EXPECT_EQ(t.counters().opens, 1u);
}

TEST(LinkTransport, RejectsAnythingButOneValidFrame) {
  ScriptedTransport t(config());
  t.service(Clock::time_point{});
  auto f = heartbeat_frame(1);
  f.push_back(0);
  const Status st = t.send(f, Clock::time_point{});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kInvalidInput);
  f.pop_back();
  f[9] ^= 1;  // CRC now wrong
  EXPECT_EQ(t.send(f, Clock::time_point{}).error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(t.counters().send_errors, 0u);
}

TEST(LinkTransport, FailedOpensBackOffWithDoublingDelayUpToTheMaximum) {
  ScriptedTransport t(config());
  t.open_ok = false;
  auto now = Clock::time_point{} + 10s;
  t.service(now);
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.retry_at(), now + 100ms);
  EXPECT_EQ(t.last_error(), "no device");
  t.service(now + 99ms);  // too early: no attempt
  EXPECT_EQ(t.opens, 1);
  const std::chrono::milliseconds expected_delays[] = {200ms, 400ms, 400ms};
  for (const auto d : expected_delays) {
    now = t.retry_at();
    t.service(now);
    EXPECT_EQ(t.retry_at(), now + d);
  }
  EXPECT_EQ(t.counters().open_failures, 4u);
  EXPECT_EQ(t.closes, 4);  // every failed open releases what it got
  t.open_ok = true;
  t.service(t.retry_at());
  EXPECT_EQ(t.state(), LinkState::kUp);
  EXPECT_EQ(t.counters().opens, 1u);
}

TEST(LinkTransport, HotplugArrivalRetriesBeforeTheBackoffEnds) {
  ScriptedTransport t(config());
  t.open_ok = false;
  const auto now = Clock::time_point{} + 1s;
  t.service(now);
  t.open_ok = true;
  t.arrived = true;
  t.service(now + 1ms);
  EXPECT_EQ(t.state(), LinkState::kUp);
}

TEST(LinkTransport, DeviceGoneDropsTheLinkAndTheDelayRestartsAtTheMinimum) {
  ScriptedTransport t(config());
  t.open_ok = false;
  auto now = Clock::time_point{} + 1s;
  t.service(now);
  now = t.retry_at();
  t.service(now);  // second failure: delay is now 400 ms
  t.open_ok = true;
  now = t.retry_at();
  t.service(now);
  ASSERT_EQ(t.state(), LinkState::kUp);
  t.write_result = IoStatus::kGone;
  EXPECT_EQ(t.send(heartbeat_frame(2), now).error().code, ErrorCode::kIo);
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.retry_at(), now + 100ms);
  EXPECT_EQ(t.counters().link_losses, 1u);
  EXPECT_EQ(t.send(heartbeat_frame(3), now).error().code, ErrorCode::kIo);  // link not up
  EXPECT_EQ(t.counters().send_errors, 2u);
}

TEST(LinkTransport, RepeatedTimeoutsDropTheLinkAndASuccessResetsTheCount) {
  ScriptedTransport t(config());
  const auto now = Clock::time_point{} + 1s;
  t.service(now);
  t.write_result = IoStatus::kTimeout;
  EXPECT_EQ(t.send(heartbeat_frame(1), now).error().code, ErrorCode::kTimeout);
  EXPECT_EQ(t.send(heartbeat_frame(2), now).error().code, ErrorCode::kTimeout);
  t.write_result = IoStatus::kOk;
  EXPECT_TRUE(t.send(heartbeat_frame(3), now).ok());
  t.write_result = IoStatus::kTimeout;
  for (int i = 0; i < 2; ++i) (void)t.send(heartbeat_frame(4), now);
  EXPECT_EQ(t.state(), LinkState::kUp);
  (void)t.send(heartbeat_frame(5), now);
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().send_timeouts, 5u);
  EXPECT_EQ(t.counters().link_losses, 1u);
  t.service(now + 100ms);
  EXPECT_EQ(t.state(), LinkState::kUp);
  EXPECT_EQ(t.counters().opens, 2u);
}

TEST(LinkTransport, ReceiveErrorsCountTowardsLinkLoss) {
  ScriptedTransport t(config());
  const auto now = Clock::time_point{} + 1s;
  t.service(now);
  t.read_result = IoStatus::kError;
  t.service(now);
  t.service(now);
  EXPECT_EQ(t.state(), LinkState::kUp);
  t.service(now);
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  t.read_result = IoStatus::kGone;
  t.service(now + 100ms);  // reopens, then the read finds the device gone
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().link_losses, 2u);
}

TEST(LinkTransport, QueueKeepsTheNewestFramesInOrder) {
  ScriptedTransport t(config());
  for (std::uint16_t i = 0; i < kMaxQueuedFrames + 3; ++i) t.to_deliver.push_back(heartbeat_frame(i));
  t.service(Clock::time_point{});
  EXPECT_EQ(t.counters().frames_received, kMaxQueuedFrames + 3);
  EXPECT_EQ(t.counters().rx_queue_drops, 3u);
  const auto first = t.receive();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, heartbeat_frame(3));
  std::size_t n = 1;
  while (t.receive()) ++n;
  EXPECT_EQ(n, kMaxQueuedFrames);
}

TEST(LinkTransport, StatusNamesStateAndEveryCounter) {
  ScriptedTransport t(config());
  t.service(Clock::time_point{});
  (void)t.send(heartbeat_frame(1), Clock::time_point{});
  const std::string s = format_status(t);
  EXPECT_EQ(s.rfind("scripted state=up\nframes_sent=1 bytes_sent=0 ", 0), 0u) << s;
  EXPECT_NE(s.find("link_losses=0\n"), std::string::npos) << s;
}

}  // namespace
}  // namespace sov::belt_link
