// The fake transport the belt link's own tests drive: records sends, injects frames and link events.
#include <gtest/gtest.h>

#include "../belt_protocol/test_util.hpp"
#include "sov/belt_link/fake_transport.h"

namespace sov::belt_link {
namespace {

using namespace std::chrono_literals;
using belt::test::heartbeat_frame;

TEST(FakeTransport, RecordsSentFramesOnceUp) {
  FakeTransport t;
  const auto now = Clock::time_point{} + 1s;
  EXPECT_EQ(t.send(heartbeat_frame(1), now).error().code, ErrorCode::kIo);
  t.service(now);
  ASSERT_EQ(t.state(), LinkState::kUp);
  ASSERT_TRUE(t.send(heartbeat_frame(2), now).ok());
  ASSERT_EQ(t.sent().size(), 1u);
  EXPECT_EQ(t.sent()[0], heartbeat_frame(2));
  EXPECT_EQ(t.counters().frames_sent, 1u);
  EXPECT_EQ(t.counters().send_errors, 1u);
}

TEST(FakeTransport, InjectedFramesAreReceivedAndGarbageIsCounted) {
  FakeTransport t;
  t.inject(heartbeat_frame(5));
  const belt::test::Bytes garbage = {1, 2, 3};
  t.inject(garbage);
  auto f = t.receive();
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(*f, heartbeat_frame(5));
  EXPECT_FALSE(t.receive().has_value());
  EXPECT_EQ(t.counters().rx_bad_frames, 1u);
  EXPECT_EQ(t.counters().rx_discarded_bytes, 3u);
}

TEST(FakeTransport, DropLinkBacksOffThenRecovers) {
  FakeTransport t;
  const auto now = Clock::time_point{} + 1s;
  t.service(now);
  t.drop_link(now);
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().link_losses, 1u);
  t.set_available(false);
  t.service(now + 100ms);
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().open_failures, 1u);
  t.set_available(true);
  t.service(now + 150ms);
  EXPECT_EQ(t.state(), LinkState::kBackoff);  // backoff not over yet
  t.service(now + 200ms);
  EXPECT_EQ(t.state(), LinkState::kUp);
  EXPECT_EQ(t.counters().opens, 2u);
}

TEST(FakeTransport, InjectedSendFailuresAreCounted) {
  FakeTransport t;
  t.service(Clock::time_point{});
  t.fail_next_sends(1, ErrorCode::kTimeout);
  EXPECT_EQ(t.send(heartbeat_frame(1), Clock::time_point{}).error().code, ErrorCode::kTimeout);
  EXPECT_TRUE(t.send(heartbeat_frame(2), Clock::time_point{}).ok());
  EXPECT_EQ(t.counters().send_timeouts, 1u);
  EXPECT_EQ(t.sent().size(), 1u);
}

}  // namespace
}  // namespace sov::belt_link
