// The serial transport against the belt firmware itself: sov-belt-sim --pty as a child process.
// Heartbeat -> BeltStatus, Config -> Ack, a host that reconnects without restarting the belt, and the
// belt going away -> link loss on the host.
#include <gtest/gtest.h>

#include <csignal>

#include "../belt_sim/child_process.hpp"
#include "link_test_util.hpp"
#include "sov/belt/protocol.hpp"
#include "sov/belt_link/serial_transport.h"

namespace sov::belt_link {
namespace {

using namespace std::chrono_literals;
using belt::test::Bytes;

class SerialBeltSimTest : public ::testing::Test {
 protected:
  void SetUp() override {
    child_ = std::make_unique<sov::test::ChildProcess>(
        std::vector<std::string>{std::string(SOV_BIN_DIR) + "/sov-belt-sim", "--pty", "--actuators", "12",
                                 "--log", "/dev/null", "--exit-after-ms", "60000"});
    ASSERT_TRUE(child_->started());
    const auto first = child_->read_line(Clock::now() + 10s);
    ASSERT_TRUE(first.has_value()) << "no first line from sov-belt-sim";
    ASSERT_EQ(first->rfind("pty /dev/", 0), 0u) << *first;
    path_ = first->substr(4);
    cfg_.receive_timeout = 10ms;
    cfg_.send_timeout = 50ms;
  }

  /// Sends `frame`, then services until a message of `type` comes back. The belt answers within
  /// 100 ms (spec 3.4); 5 s leaves room for a loaded CI machine under ASan.
  static std::optional<belt::Message> exchange(Transport& t, const Bytes& frame, belt::MsgType type) {
    const Status st = t.send(frame, Clock::now());
    EXPECT_TRUE(st.ok()) << st.error().message;
    const auto until = Clock::now() + 5s;
    while (Clock::now() < until) {
      t.service(Clock::now());
      while (auto f = t.receive()) {
        belt::Message m;
        if (belt::decode(*f, m).ok() && m.type == type) return m;
      }
    }
    return std::nullopt;
  }

  std::unique_ptr<sov::test::ChildProcess> child_;
  std::string path_;
  TransportConfig cfg_;
};

TEST_F(SerialBeltSimTest, HeartbeatGetsBeltStatusAndConfigGetsAck) {
  SerialTransport t(path_, 115200, cfg_);
  t.service(Clock::now());
  ASSERT_EQ(t.state(), LinkState::kUp) << t.last_error();
  const auto status = exchange(t, test::heartbeat_frame(1), belt::MsgType::kBeltStatus);
  ASSERT_TRUE(status.has_value()) << "no BeltStatus after a Heartbeat";
  EXPECT_EQ(status->status.actuator_count, 12);

  belt::Config cfg;
  cfg.pattern_set = belt::PatternSet::kSparse;
  cfg.max_active = 3;
  const auto ack = exchange(t, belt::test::encode_vec(7, cfg), belt::MsgType::kAck);
  ASSERT_TRUE(ack.has_value()) << "no Ack for the Config";
  EXPECT_EQ(ack->ack.acked_type, static_cast<std::uint8_t>(belt::MsgType::kConfig));
  EXPECT_EQ(ack->ack.acked_seq, 7);
  EXPECT_EQ(ack->ack.status, belt::AckStatus::kOk);
  EXPECT_EQ(t.counters().rx_bad_frames, 0u);
}

TEST_F(SerialBeltSimTest, HostReconnectsWithoutRestartingTheBelt) {
  {
    SerialTransport t(path_, 115200, cfg_);
    t.service(Clock::now());
    ASSERT_TRUE(exchange(t, test::heartbeat_frame(1), belt::MsgType::kBeltStatus).has_value());
  }  // the daemon restarts: the port is closed and opened again
  SerialTransport t(path_, 115200, cfg_);
  t.service(Clock::now());
  ASSERT_EQ(t.state(), LinkState::kUp) << t.last_error();
  belt::Config cfg;
  const auto ack = exchange(t, belt::test::encode_vec(2, cfg), belt::MsgType::kAck);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->ack.acked_seq, 2);
}

TEST_F(SerialBeltSimTest, BeltGoingAwayDropsTheLink) {
  SerialTransport t(path_, 115200, cfg_);
  t.service(Clock::now());
  ASSERT_TRUE(exchange(t, test::heartbeat_frame(1), belt::MsgType::kBeltStatus).has_value());
  child_->signal(SIGKILL);  // the belt's end of the pty closes
  for (int i = 0; i < 100 && t.state() == LinkState::kUp; ++i) t.service(Clock::now());
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().link_losses, 1u);
}

}  // namespace
}  // namespace sov::belt_link
