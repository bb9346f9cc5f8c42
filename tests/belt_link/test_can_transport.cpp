// The CAN transport against a peer exchanging struct can_frame / canfd_frame over a socket pair:
// classic and FD frames both ways, garbage / truncated / corrupted / lost segments, foreign ids and
// wrong DLCs counted and skipped, error frames, bus-off -> link loss and recovery, a stalled bus.
// Plus the same exchange on a real vcan0, which skips where the kernel has no AF_CAN.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>

#include "can_peer.hpp"
#include "link_test_util.hpp"
#include "sov/belt_link/status.h"

namespace sov::belt_link {
namespace {

using namespace std::chrono_literals;
using belt::kCanIdBelt;
using belt::kCanIdHostControl;
using belt::kCanIdHostScene;
using belt::test::Bytes;
using belt::test::heartbeat_frame;
using test::CanPeer;
using test::receive_within;
using test::status_frame;

class CanTransportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cfg_.receive_timeout = 10ms;
    cfg_.send_timeout = 20ms;
    cfg_.backoff_min = 50ms;
  }
  std::unique_ptr<CanTransport> make(bool use_fd, bool socket_fd) {
    auto t = std::make_unique<CanTransport>("can0", use_fd, cfg_, peer_.opener(socket_fd));
    t->service(Clock::now());
    return t;
  }
  CanPeer peer_;
  TransportConfig cfg_;
};

TEST_F(CanTransportTest, ClassicFramesBothWaysOnTheProtocolIds) {
  auto t = make(false, false);
  ASSERT_EQ(t->state(), LinkState::kUp) << t->last_error();
  EXPECT_EQ(t->describe(), "can:can0");

  ASSERT_TRUE(t->send(heartbeat_frame(0x0102), Clock::now()).ok());
  const auto raw = peer_.read_all();
  ASSERT_EQ(raw.size(), 3u);  // 17 bytes: 7 + 7 + 3, DLCs 8, 8, 4 (docs/belt-protocol.md 5.4)
  EXPECT_EQ(raw[0].data.size(), 8u);
  EXPECT_EQ(raw[1].data.size(), 8u);
  EXPECT_EQ(raw[2].data.size(), 4u);
  for (const auto& f : raw) {
    EXPECT_EQ(f.id, kCanIdHostControl);
    EXPECT_EQ(f.wire_size, CAN_MTU);
  }
  EXPECT_EQ(raw[0].data[0], belt::kPciSot);
  EXPECT_EQ(raw[2].data[0], belt::kPciEot | 2);
  EXPECT_EQ(t->counters().bytes_sent, 20u);

  std::mt19937 rng(3);
  const Bytes scene = belt::test::encode_vec(4, belt::test::random_scene(rng, 32));
  ASSERT_TRUE(t->send(scene, Clock::now()).ok());
  const auto frames = peer_.read_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].first, kCanIdHostScene);
  EXPECT_EQ(frames[0].second, scene);

  peer_.send_frame(kCanIdBelt, status_frame(1), false);
  const auto got = receive_within(*t);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, status_frame(1));
}

TEST_F(CanTransportTest, FdFramesBothWaysWhenTheInterfaceHasFd) {
  auto t = make(true, true);
  ASSERT_EQ(t->state(), LinkState::kUp) << t->last_error();
  EXPECT_EQ(t->describe(), "can:can0,fd");
  std::mt19937 rng(4);
  const Bytes scene = belt::test::encode_vec(5, belt::test::random_scene(rng, 32));
  ASSERT_TRUE(t->send(scene, Clock::now()).ok());
  const auto raw = peer_.read_all();
  ASSERT_EQ(raw.size(), belt::can_segment_count(scene.size(), belt::kCanFdMtu));
  for (const auto& f : raw) EXPECT_EQ(f.wire_size, CANFD_MTU);
  EXPECT_EQ(raw[0].data.size(), 64u);

  peer_.send_frame(kCanIdBelt, status_frame(2), true);
  const auto got = receive_within(*t);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, status_frame(2));
}

TEST_F(CanTransportTest, ClassicTransportOnAnFdInterfaceStillReadsBoth) {
  auto t = make(false, true);
  peer_.send_frame(kCanIdBelt, status_frame(3), true);
  peer_.send_frame(kCanIdBelt, status_frame(4), false);
  ASSERT_EQ(receive_within(*t), status_frame(3));
  ASSERT_EQ(receive_within(*t), status_frame(4));
}

TEST_F(CanTransportTest, FdRequestedOnAClassicInterfaceFailsToOpen) {
  auto t = make(true, false);
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  EXPECT_EQ(t->counters().open_failures, 1u);
  EXPECT_NE(t->last_error().find("no CAN FD"), std::string::npos) << t->last_error();
}

TEST_F(CanTransportTest, BadInputIsCountedAndSkippedAndTheNextFrameDelivered) {
  auto t = make(false, false);
  const auto seg = CanPeer::segments(status_frame(5), belt::kCanClassicMtu);
  ASSERT_GE(seg.size(), 4u);

  peer_.write_classic(0x300, seg[0]);                      // foreign id
  peer_.write_classic(kCanIdBelt | CAN_EFF_FLAG, seg[0]);  // extended id
  peer_.write_classic(kCanIdBelt | CAN_RTR_FLAG, {});      // remote request
  peer_.write_classic(kCanIdBelt, seg[0], 0);              // DLC 0
  peer_.write_classic(kCanIdBelt, seg[0], 12);             // DLC beyond classic
  peer_.write_fd(kCanIdBelt, seg[0]);  // an FD frame on a classic socket: not a CAN_MTU read
  const std::uint8_t junk[5] = {1, 2, 3, 4, 5};
  peer_.write_raw(junk, sizeof junk);  // truncated: not a CAN frame
  // A frame with a lost segment.
  peer_.write_classic(kCanIdBelt, seg[0]);
  peer_.write_classic(kCanIdBelt, seg[2]);
  // A corrupted frame: every segment there, one byte flipped (CRC fails).
  for (std::size_t i = 0; i < seg.size(); ++i) {
    Bytes s = seg[i];
    if (i == 2) s[3] ^= 0x40;
    peer_.write_classic(kCanIdBelt, s);
  }
  // A truncated frame (no EOT), then a continuation without a start (orphan).
  peer_.write_classic(kCanIdBelt, seg[0]);
  peer_.write_classic(kCanIdBelt, seg[1]);
  peer_.send_frame(kCanIdBelt, status_frame(6), false);  // aborts the truncated one: SOT while active
  peer_.write_classic(kCanIdBelt, seg[3]);               // orphan
  peer_.send_frame(kCanIdBelt, status_frame(7), false);

  std::vector<Bytes> got;
  for (int i = 0; i < 5 && got.size() < 2; ++i) {
    t->service(Clock::now());
    while (auto f = t->receive()) got.push_back(*f);
  }
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], status_frame(6));
  EXPECT_EQ(got[1], status_frame(7));
  const TransportCounters& c = t->counters();
  EXPECT_EQ(t->bus_counters().foreign_frames, 3u);
  // DLC 0, DLC 12, the FD-sized read, the 5-byte read, the lost segment, the CRC, the abort.
  EXPECT_EQ(c.rx_bad_frames, 7u);
  EXPECT_EQ(c.rx_discarded_bytes, 3 * CAN_MTU + 2 * CAN_MTU + CANFD_MTU + 5 + seg[3].size());
  EXPECT_EQ(c.frames_received, 2u);
  EXPECT_EQ(t->state(), LinkState::kUp);
}

TEST_F(CanTransportTest, WrongFdLengthIsABadFrame) {
  auto t = make(false, true);
  const auto seg = CanPeer::segments(status_frame(8), belt::kCanFdMtu);
  peer_.write_fd(kCanIdBelt, seg[0], 13);  // 13 is no CAN FD length
  peer_.send_frame(kCanIdBelt, status_frame(9), true);
  ASSERT_EQ(receive_within(*t), status_frame(9));
  EXPECT_EQ(t->counters().rx_bad_frames, 1u);
}

can_frame error_frame(std::uint32_t err_class, std::uint8_t ctrl, std::uint8_t tec, std::uint8_t rec) {
  can_frame f{};
  f.can_id = CAN_ERR_FLAG | err_class;
  f.len = CAN_ERR_DLC;
  f.data[1] = ctrl;
  f.data[6] = tec;
  f.data[7] = rec;
  return f;
}

TEST_F(CanTransportTest, ErrorFramesAreCountedAndBusOffDropsTheLinkUntilReopened) {
  auto t = make(false, false);
  const can_frame passive = error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 130, 5);
  peer_.write_raw(&passive, sizeof passive);
  t->service(Clock::now());
  EXPECT_EQ(t->state(), LinkState::kUp) << "error passive is not bus-off";
  EXPECT_EQ(t->bus_counters().controller_problems, 1u);
  EXPECT_EQ(t->bus_counters().tx_error_count, 130);

  const can_frame busoff = error_frame(CAN_ERR_BUSOFF | CAN_ERR_CNT, 0, 255, 5);
  peer_.write_raw(&busoff, sizeof busoff);
  t->service(Clock::now());
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  EXPECT_EQ(t->bus_counters().bus_off, 1u);
  EXPECT_EQ(t->counters().link_losses, 1u);
  EXPECT_FALSE(t->send(heartbeat_frame(1), Clock::now()).ok());

  t->service(t->retry_at());  // reopen: a fresh socket
  ASSERT_EQ(t->state(), LinkState::kUp);
  EXPECT_EQ(peer_.opens, 2);
  const can_frame restarted = error_frame(CAN_ERR_RESTARTED, 0, 0, 0);
  peer_.write_raw(&restarted, sizeof restarted);
  peer_.send_frame(kCanIdBelt, status_frame(10), false);
  ASSERT_EQ(receive_within(*t), status_frame(10));
  EXPECT_EQ(t->bus_counters().restarts, 1u);
  EXPECT_EQ(t->bus_counters().error_frames, 3u);
  const std::string s = format_status(*t);
  EXPECT_NE(s.find("bus_off=1"), std::string::npos) << s;
}

TEST_F(CanTransportTest, MissingInterfaceBacksOffAndRecovers) {
  peer_.available = false;
  auto t = make(false, false);
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  peer_.available = true;
  t->service(t->retry_at());
  EXPECT_EQ(t->state(), LinkState::kUp);
}

TEST_F(CanTransportTest, PeerClosingDropsTheLink) {
  auto t = make(false, false);
  peer_.close();
  t->service(Clock::now());
  EXPECT_EQ(t->state(), LinkState::kBackoff);
  EXPECT_EQ(t->counters().link_losses, 1u);
}

TEST_F(CanTransportTest, StalledBusGivesSendTimeoutsNotAHang) {
  cfg_.max_consecutive_errors = 1000;
  auto t = make(false, false);
  std::mt19937 rng(6);
  const Bytes scene = belt::test::encode_vec(1, belt::test::random_scene(rng, 32));
  for (int i = 0; i < 5000 && t->counters().send_timeouts < 2; ++i) (void)t->send(scene, Clock::now());
  EXPECT_EQ(t->counters().send_timeouts, 2u);
  EXPECT_EQ(t->state(), LinkState::kUp);
  (void)peer_.read_all();  // the bus drains; the next frame gets through whole
  ASSERT_TRUE(t->send(heartbeat_frame(3), Clock::now()).ok());
  const auto frames = peer_.read_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].second, heartbeat_frame(3));
}

// A real vcan0 (`ip link add dev vcan0 type vcan && ip link set up vcan0`): the transport and a raw
// socket standing in for the belt on the same virtual bus.
TEST(CanTransportVcan, ExchangesFramesOnARealVcan) {
  auto probe = open_can_raw("vcan0", kCanIdHostControl);
  if (!probe.ok()) GTEST_SKIP() << "no vcan0 here (" << probe.error().message << ")";
  const int belt_fd = probe->fd;
  TransportConfig cfg;
  cfg.receive_timeout = 20ms;
  CanTransport t("vcan0", false, cfg);
  t.service(Clock::now());
  ASSERT_EQ(t.state(), LinkState::kUp) << t.last_error();
  ASSERT_TRUE(t.send(heartbeat_frame(1), Clock::now()).ok());
  belt::CanChannel ch;
  bool got_heartbeat = false;
  for (int i = 0; i < 10 && !got_heartbeat; ++i) {
    can_frame f{};
    pollfd p{belt_fd, POLLIN, 0};
    if (::poll(&p, 1, 50) <= 0) continue;
    if (::read(belt_fd, &f, sizeof f) != sizeof f) continue;
    got_heartbeat = ch.push({f.data, f.len}) == belt::CanChannel::Event::kFrame;
  }
  EXPECT_TRUE(got_heartbeat);
  for (const Bytes& s : CanPeer::segments(status_frame(1), belt::kCanClassicMtu)) {
    can_frame f{};
    f.can_id = kCanIdBelt;
    f.len = static_cast<std::uint8_t>(s.size());
    std::memcpy(f.data, s.data(), s.size());
    ASSERT_EQ(::write(belt_fd, &f, sizeof f), static_cast<ssize_t>(sizeof f));
  }
  std::optional<Bytes> got;
  for (int i = 0; i < 10 && !got; ++i) {
    t.service(Clock::now());
    got = t.receive();
  }
  ::close(belt_fd);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, status_frame(1));
}

TEST(CanTransportConfig, ClassicCanSendDeadlineCoversAFullSceneOnTheBus) {
  TransportConfig short_deadline;
  short_deadline.send_timeout = std::chrono::milliseconds(20);
  EXPECT_EQ(CanTransport::effective_config(short_deadline, false).send_timeout,
            CanTransport::kClassicCanMinSendTimeout);
  // CAN FD carries a full scene in 9 frames: the caller's deadline stands.
  EXPECT_EQ(CanTransport::effective_config(short_deadline, true).send_timeout, std::chrono::milliseconds(20));
  // A longer deadline than the floor is kept.
  TransportConfig long_deadline;
  long_deadline.send_timeout = std::chrono::milliseconds(100);
  EXPECT_EQ(CanTransport::effective_config(long_deadline, false).send_timeout,
            std::chrono::milliseconds(100));
}

}  // namespace
}  // namespace sov::belt_link
