#include <gtest/gtest.h>

#include <array>

#include "sov/belt/protocol.hpp"
#include "sov/belt_output/null_transport.h"

namespace sov::belt_output {
namespace {

TEST(NullTransport, UpAfterServiceAcceptsWholeValidFramesOnly) {
  NullTransport t;
  std::array<std::uint8_t, belt::kMaxFrameSize> buf{};
  const auto n = belt::encode(1, belt::Heartbeat{}, buf);
  ASSERT_TRUE(n.ok());
  const std::span<const std::uint8_t> frame(buf.data(), n.value);
  const belt_link::Clock::time_point now{};
  EXPECT_FALSE(t.send(frame, now).ok());  // not opened yet
  t.service(now);
  EXPECT_EQ(t.state(), belt_link::LinkState::kUp);
  EXPECT_TRUE(t.send(frame, now).ok());
  EXPECT_EQ(t.send(frame.first(frame.size() - 1), now).error().code, ErrorCode::kInvalidInput);
  EXPECT_FALSE(t.send(std::span<const std::uint8_t>(buf.data(), n.value + 1), now).ok());  // a byte too many
  EXPECT_EQ(t.counters().frames_sent, 1u);
  EXPECT_EQ(t.counters().bytes_sent, n.value);
  EXPECT_EQ(t.counters().send_errors, 3u);
  EXPECT_FALSE(t.receive());
}

}  // namespace
}  // namespace sov::belt_output
