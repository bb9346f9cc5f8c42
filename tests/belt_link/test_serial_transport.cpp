// The serial transport against a real pseudo-terminal peer: frames both ways, garbage / truncated /
// corrupted / overlong input counted and skipped, the peer vanishing and coming back, a peer that
// stops reading.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "link_test_util.hpp"
#include "pty_peer.hpp"
#include "sov/belt_link/serial_transport.h"

namespace sov::belt_link {
namespace {

using namespace std::chrono_literals;
using belt::test::Bytes;
using belt::test::heartbeat_frame;
using test::PtyPeer;
using test::receive_within;
using test::serial_wire;
using test::status_frame;

class SerialTransportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/sov_serial_XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    link_ = dir_ / "belt";
    peer_ = std::make_unique<PtyPeer>(link_);
    ASSERT_TRUE(peer_->ok()) << "no pseudo-terminal";
    cfg_.receive_timeout = 20ms;
    cfg_.send_timeout = 20ms;
    cfg_.backoff_min = 50ms;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::filesystem::path dir_, link_;
  std::unique_ptr<PtyPeer> peer_;
  TransportConfig cfg_;
};

TEST_F(SerialTransportTest, FramesTravelBothWays) {
  SerialTransport t(link_.string(), 115200, cfg_);
  EXPECT_EQ(t.describe(), "serial:" + link_.string() + "@115200");
  t.service(Clock::now());
  ASSERT_EQ(t.state(), LinkState::kUp) << t.last_error();

  ASSERT_TRUE(t.send(heartbeat_frame(1), Clock::now()).ok());
  ASSERT_TRUE(t.send(heartbeat_frame(2), Clock::now()).ok());
  const Bytes wire = peer_->read_all();
  ASSERT_FALSE(wire.empty());
  EXPECT_EQ(wire[0], 0x00) << "a delimiter first, so the belt drops any partial data";
  EXPECT_EQ(wire.size(), 1 + 2 * serial_wire(heartbeat_frame(1)).size());
  EXPECT_EQ(t.counters().bytes_sent, wire.size());

  peer_->write(serial_wire(status_frame(7)));
  const auto got = receive_within(t);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, status_frame(7));
  EXPECT_EQ(t.counters().frames_received, 1u);
  EXPECT_EQ(t.counters().rx_bad_frames, 0u);
}

TEST_F(SerialTransportTest, SentFramesDecodeOnThePeer) {
  SerialTransport t(link_.string(), 115200, cfg_);
  t.service(Clock::now());
  std::mt19937 rng(5);
  const Bytes scene = belt::test::encode_vec(9, belt::test::random_scene(rng, 32));
  ASSERT_TRUE(t.send(scene, Clock::now()).ok());
  const auto frames = peer_->read_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], scene);
}

TEST_F(SerialTransportTest, GarbageTruncatedCorruptedAndOverlongBlocksAreCountedAndSkipped) {
  SerialTransport t(link_.string(), 115200, cfg_);
  t.service(Clock::now());
  ASSERT_EQ(t.state(), LinkState::kUp);

  const Bytes garbage = {0x13, 0x37, 0x42, 0x99, 0x05};  // not valid COBS (code 0x13 runs past the end)
  Bytes truncated = serial_wire(status_frame(1));
  truncated.resize(truncated.size() - 6);  // the belt reset mid-frame
  Bytes corrupted = serial_wire(status_frame(2));
  corrupted[12] ^= 0x10;  // a data byte with a bit error (never becomes 0x00: it is 0x00 ^ 0x10 or x ^ 0x10)
  ASSERT_NE(corrupted[12], 0x00);
  const Bytes overlong(3000, 0xAA);

  Bytes stream = garbage;
  stream.push_back(0x00);
  stream.insert(stream.end(), truncated.begin(), truncated.end());
  stream.push_back(0x00);
  stream.insert(stream.end(), corrupted.begin(), corrupted.end());  // ends with its own delimiter
  stream.insert(stream.end(), overlong.begin(), overlong.end());
  stream.push_back(0x00);
  const Bytes valid = serial_wire(status_frame(3));
  stream.insert(stream.end(), valid.begin(), valid.end());
  peer_->write(stream);

  const auto got = receive_within(t);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, status_frame(3));
  EXPECT_FALSE(t.receive().has_value());
  EXPECT_EQ(t.counters().rx_bad_frames, 4u);
  EXPECT_EQ(t.counters().rx_discarded_bytes,
            garbage.size() + truncated.size() + (corrupted.size() - 1) + overlong.size());
  EXPECT_EQ(t.counters().bytes_received, stream.size());
  EXPECT_EQ(t.counters().frames_received, 1u);
  EXPECT_EQ(t.state(), LinkState::kUp) << "bad input is not a link failure";
}

TEST_F(SerialTransportTest, FrameSplitAcrossReadsIsReassembled) {
  SerialTransport t(link_.string(), 115200, cfg_);
  t.service(Clock::now());
  const Bytes wire = serial_wire(status_frame(4));
  peer_->write(Bytes(wire.begin(), wire.begin() + 10));
  t.service(Clock::now());
  EXPECT_FALSE(t.receive().has_value());
  peer_->write(Bytes(wire.begin() + 10, wire.end()));
  const auto got = receive_within(t);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, status_frame(4));
}

TEST_F(SerialTransportTest, PeerVanishingDropsTheLinkAndItReopensWhenThePeerIsBack) {
  SerialTransport t(link_.string(), 115200, cfg_);
  t.service(Clock::now());
  ASSERT_EQ(t.state(), LinkState::kUp);

  peer_.reset();  // cable pulled: the master closes, the slave hangs up
  t.service(Clock::now());
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().link_losses, 1u);
  EXPECT_FALSE(t.send(heartbeat_frame(1), Clock::now()).ok());

  t.service(t.retry_at());  // the old slave is gone with its master: the reopen fails
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_GE(t.counters().open_failures, 1u);

  peer_ = std::make_unique<PtyPeer>(link_);  // plugged back in
  ASSERT_TRUE(peer_->ok());
  t.service(t.retry_at());
  ASSERT_EQ(t.state(), LinkState::kUp) << t.last_error();
  EXPECT_EQ(t.counters().opens, 2u);
  ASSERT_TRUE(t.send(heartbeat_frame(2), Clock::now()).ok());
  const auto frames = peer_->read_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], heartbeat_frame(2));
  peer_->write(serial_wire(status_frame(5)));
  const auto got = receive_within(t);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, status_frame(5));
}

TEST_F(SerialTransportTest, PeerThatStopsReadingGivesSendTimeoutsNotAHang) {
  cfg_.max_consecutive_errors = 1000;  // keep the link up: this test looks at the timeouts alone
  SerialTransport t(link_.string(), 115200, cfg_);
  t.service(Clock::now());
  std::mt19937 rng(1);
  const Bytes scene = belt::test::encode_vec(1, belt::test::random_scene(rng, 32));
  int sent_ok = 0;
  for (int i = 0; i < 2000 && t.counters().send_timeouts < 3; ++i) {
    if (t.send(scene, Clock::now()).ok()) ++sent_ok;
  }
  EXPECT_GE(t.counters().send_timeouts, 3u) << "the pty buffer never filled after " << sent_ok << " frames";
  EXPECT_EQ(t.counters().frames_sent, static_cast<std::uint64_t>(sent_ok));
  EXPECT_EQ(t.state(), LinkState::kUp);

  // The peer drains; the next frame starts with a delimiter, so the partial one costs only itself.
  (void)peer_->read_all(20);
  ASSERT_TRUE(t.send(heartbeat_frame(9), Clock::now()).ok());
  const auto frames = peer_->read_frames();
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames.back(), heartbeat_frame(9));
}

TEST_F(SerialTransportTest, RepeatedSendTimeoutsDropTheLink) {
  cfg_.max_consecutive_errors = 2;
  SerialTransport t(link_.string(), 115200, cfg_);
  t.service(Clock::now());
  std::mt19937 rng(2);
  const Bytes scene = belt::test::encode_vec(1, belt::test::random_scene(rng, 32));
  for (int i = 0; i < 2000 && t.state() == LinkState::kUp; ++i) (void)t.send(scene, Clock::now());
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().send_timeouts, 2u);
  EXPECT_EQ(t.counters().link_losses, 1u);
}

TEST_F(SerialTransportTest, MissingDeviceBacksOff) {
  SerialTransport t((dir_ / "nothing").string(), 115200, cfg_);
  t.service(Clock::now());
  EXPECT_EQ(t.state(), LinkState::kBackoff);
  EXPECT_EQ(t.counters().open_failures, 1u);
  EXPECT_NE(t.last_error().find("No such file"), std::string::npos) << t.last_error();
}

}  // namespace
}  // namespace sov::belt_link
