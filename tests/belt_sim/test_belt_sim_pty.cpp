// sov-belt-sim --pty driven the way the daemon drives the belt: COBS-framed Heartbeats (5 Hz) and
// SceneFrames (15 Hz) written to the pseudo-terminal's slave; the assertions read the child's JSON log.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "sim_log.hpp"
#include "sov/belt/cobs.hpp"
#include "sov/belt/protocol.hpp"

namespace sov::belt {
namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;
using test::drives_only_side;
using test::is_actuators;
using test::SimLog;
using namespace std::chrono_literals;

constexpr std::int64_t kLinkTimeoutMs = 500;  // the belt's default (spec 3.3)
constexpr std::int64_t kCueMs = 1500;         // the link-lost cue's duration (spec 10.4)
// "Stops scene rendering within 20 ms" (spec 6) holds on the belt's MCU and is asserted exactly, with an
// injected clock, in tests/belt_firmware. Here the simulator is a host process on a shared CI machine
// (2 cores, the ASan suite running in parallel), so its 5 ms loop may be descheduled: the allowance adds
// that scheduling delay to the spec's reaction time.
constexpr std::int64_t kReactMs = 20 + 80;

/// The host side: writes Heartbeats and SceneFrames on a schedule, reads the belt's frames back.
class Host {
 public:
  explicit Host(int fd) : fd_(fd) {}

  void set_object(std::int16_t azimuth_cdeg) { azimuth_ = azimuth_cdeg; }
  void set_sending(bool on) { sending_ = on; }

  void write_raw(const std::vector<std::uint8_t>& bytes) const {
    std::size_t off = 0;
    while (off < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
      ASSERT_GT(n, 0);
      off += static_cast<std::size_t>(n);
    }
  }

  template <typename Body>
  std::vector<std::uint8_t> wire(std::uint16_t seq, const Body& body, bool corrupt = false) const {
    std::uint8_t frame[kMaxFrameSize];
    const Result<std::size_t> f = encode(seq, body, frame);
    EXPECT_TRUE(f.ok());
    if (corrupt) frame[f.value / 2] ^= 0x04;  // one bit: the CRC no longer matches
    std::vector<std::uint8_t> out(kMaxSerialFrameSize);
    const Result<std::size_t> s = serial_encode(std::span<const std::uint8_t>(frame, f.value), out);
    out.resize(s.value);
    return out;
  }

  SceneFrame scene() const {
    SceneFrame s;
    s.mode = Mode::kWalk;
    s.object_count = 1;
    s.objects[0] = SceneObject{.id = 3,
                               .cls = ObjectClass::kObstacle,
                               .flags = 0,
                               .azimuth_cdeg = azimuth_,
                               .elevation_cdeg = 0,
                               .distance_mm = 1500,
                               .width_mm = 400,
                               .height_mm = 1000,
                               .urgency = 50,
                               .confidence = 230};
    return s;
  }

  /// Sends whatever is due, and drains what the belt sent.
  void tick() {
    const Clock::time_point now = Clock::now();
    if (sending_ && now >= next_heartbeat_) {
      Heartbeat hb;
      hb.state = HostState::kRunning;
      write_raw(wire(hb_seq_++, hb));
      next_heartbeat_ = now + 200ms;
    }
    if (sending_ && now >= next_scene_) {
      write_raw(wire(scene_seq_++, scene()));
      next_scene_ = now + 66ms;
    }
    std::uint8_t buf[512];
    for (ssize_t n; (n = ::read(fd_, buf, sizeof(buf))) > 0;) {
      std::span<const std::uint8_t> in(buf, static_cast<std::size_t>(n));
      while (!in.empty()) {
        std::span<const std::uint8_t> frame;
        in = in.subspan(deframer_.push(in, frame));
        Message m;
        if (!frame.empty() && decode(frame, m).ok() && m.type == MsgType::kBeltStatus)
          last_status_ = m.status;
      }
    }
  }

  const std::optional<BeltStatus>& last_status() const { return last_status_; }

 private:
  int fd_;
  std::int16_t azimuth_ = 6000;
  bool sending_ = false;
  std::uint16_t hb_seq_ = 1, scene_seq_ = 1;
  Clock::time_point next_heartbeat_{}, next_scene_{};
  SerialDeframer deframer_;
  std::optional<BeltStatus> last_status_;
};

TEST(BeltSimPty, RightThenLinkLostThenSilenceThenRecoveryWithGarbageCounted) {
  test::ChildProcess child(
      {std::string(SOV_BIN_DIR) + "/sov-belt-sim", "--pty", "--actuators", "8", "--exit-after-ms", "60000"});
  ASSERT_TRUE(child.started());
  const std::optional<std::string> first = child.read_line(Clock::now() + 10s);
  ASSERT_TRUE(first.has_value()) << "no first line from sov-belt-sim";
  ASSERT_EQ(first->rfind("pty /dev/", 0), 0u) << *first;
  const std::string slave = first->substr(4);
  const int fd = ::open(slave.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(fd, 0) << slave;
  termios t{};
  ASSERT_EQ(::tcgetattr(fd, &t), 0);
  ::cfmakeraw(&t);
  ASSERT_EQ(::tcsetattr(fd, TCSANOW, &t), 0);

  Host host(fd);
  SimLog log{child, [&host] { host.tick(); }};
  host.write_raw({0x00});  // discard any partial block (spec 5.1)
  host.set_object(6000);   // +60 deg
  host.set_sending(true);
  const auto right =
      log.wait_for(5s, [](const json& j) { return is_actuators(j, "up") && j.value("active", 0) > 0; });
  ASSERT_TRUE(right.has_value()) << "the belt never rendered the scene";
  EXPECT_TRUE(drives_only_side(*right, +1)) << right->dump();

  // Garbage, a truncated frame and a corrupted frame between valid ones: counted, and the next valid
  // scene is still delivered.
  std::vector<std::uint8_t> bad = {0x13, 0x37, 0xFF, 0x00};
  const std::vector<std::uint8_t> whole = host.wire(999, host.scene());
  bad.insert(bad.end(), whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(whole.size() / 2));
  bad.push_back(0x00);
  const std::vector<std::uint8_t> corrupted = host.wire(1000, host.scene(), true);
  bad.insert(bad.end(), corrupted.begin(), corrupted.end());
  host.write_raw(bad);
  const auto counted = log.wait_for(3s, [](const json& j) {
    return j.value("event", "") == "counters" && j.value("rx_crc_errors", 0) >= 1 &&
           j.value("rx_framing_errors", 0) >= 2;
  });
  ASSERT_TRUE(counted.has_value()) << "garbage not counted";
  EXPECT_EQ(counted->value("rx_crc_errors", 0), 1);
  EXPECT_EQ(counted->value("rx_framing_errors", 0), 2);
  const auto after = log.wait_for(2s, [](const json& j) {
    return j.value("event", "") == "rx" && j.value("type", "") == "scene" &&
           j.value("outcome", "") == "accepted";
  });
  ASSERT_TRUE(after.has_value()) << "no valid scene delivered after the garbage";
  ASSERT_TRUE(host.last_status().has_value()) << "no BeltStatus after the first Heartbeat";
  EXPECT_EQ(host.last_status()->actuator_count, 8);

  // The host stops: the link-lost cue within link_timeout (+ the reaction time), then silence.
  host.set_sending(false);
  const auto lost = log.wait_for(3s, [](const json& j) { return is_actuators(j, "lost"); });
  ASSERT_TRUE(lost.has_value()) << "no link-lost pattern";
  const std::int64_t last_rx = log.last_rx_ms;
  ASSERT_GE(last_rx, 0);
  const std::int64_t t_lost = lost->value("t_ms", 0);
  EXPECT_GE(t_lost - last_rx, kLinkTimeoutMs);
  EXPECT_LE(t_lost - last_rx, kLinkTimeoutMs + kReactMs);
  for (const std::string& p : lost->at("pattern").get<std::vector<std::string>>()) EXPECT_EQ(p, "link_lost");

  const auto silent = log.wait_for(4s, [](const json& j) { return is_actuators(j, "silent"); });
  ASSERT_TRUE(silent.has_value()) << "the link-lost cue never ended";
  EXPECT_EQ(silent->value("active", -1), 0);
  // The cue runs from the moment of loss (last message + timeout), not from when it was logged.
  const std::int64_t t_silent = silent->value("t_ms", 0);
  EXPECT_GE(t_silent - last_rx, kLinkTimeoutMs + kCueMs);
  EXPECT_LE(t_silent - last_rx, kLinkTimeoutMs + kCueMs + kReactMs);
  RecordProperty("link_lost_after_ms", std::to_string(t_lost - last_rx));
  RecordProperty("silent_after_ms", std::to_string(t_silent - last_rx));

  // The host comes back (object now at -60 deg): normal patterns return, no restart.
  host.set_object(-6000);
  host.set_sending(true);
  const auto left =
      log.wait_for(5s, [](const json& j) { return is_actuators(j, "up") && j.value("active", 0) > 0; });
  ASSERT_TRUE(left.has_value()) << "the belt did not recover";
  EXPECT_TRUE(drives_only_side(*left, -1)) << left->dump();

  child.signal(SIGTERM);
  const auto exit_line = log.wait_for(5s, [](const json& j) { return j.value("event", "") == "exit"; });
  ASSERT_TRUE(exit_line.has_value()) << "no exit line after SIGTERM";
  EXPECT_EQ(exit_line->value("link_losses", 0), 1);
  EXPECT_EQ(exit_line->value("rx_crc_errors", 0), 1);
  EXPECT_EQ(exit_line->value("scenes", 0), log.scenes_accepted);
  EXPECT_EQ(child.wait_exit(5s), std::optional<int>(0));
  ::close(fd);
}

TEST(BeltSimPty, SerialOnAnExistingTerminalAndConfigAcknowledged) {
  // The test owns the terminal this time: sov-belt-sim --serial opens the slave, the host is the master.
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  ASSERT_EQ(::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK), 0);
  test::ChildProcess child({std::string(SOV_BIN_DIR) + "/sov-belt-sim", "--serial", slave, "--actuators",
                            "16", "--first-azimuth-cdeg", "-18000", "--exit-after-ms", "60000"});
  ASSERT_TRUE(child.started());
  Host host(master);
  SimLog log{child, [&host] { host.tick(); }};
  const auto start = log.wait_for(10s, [](const json& j) { return j.value("event", "") == "start"; });
  ASSERT_TRUE(start.has_value());
  EXPECT_EQ(start->value("port", ""), "serial " + slave);
  EXPECT_EQ(start->value("actuators", 0), 16);
  EXPECT_EQ(start->value("spacing_cdeg", 0), 2250);

  Config cfg;
  cfg.pattern_set = PatternSet::kContinuous;
  cfg.intensity_max = 100;
  host.write_raw(host.wire(1, cfg));
  host.set_object(9000);  // +90 deg: actuator 12 of 16 starting behind (-180 + 12 * 22.5)
  host.set_sending(true);
  const auto steady =
      log.wait_for(5s, [](const json& j) { return is_actuators(j, "up") && j.value("active", 0) > 0; });
  ASSERT_TRUE(steady.has_value());
  if (log.acks_sent == 0) (void)log.wait_for(2s, [&log](const json&) { return log.acks_sent > 0; });
  EXPECT_EQ(log.acks_sent, 1) << "the Config was not acknowledged";
  const std::vector<int> intensity = steady->at("intensity").get<std::vector<int>>();
  const std::vector<std::string> pattern = steady->at("pattern").get<std::vector<std::string>>();
  ASSERT_EQ(intensity.size(), 16u);
  EXPECT_EQ(pattern[12], "steady");
  EXPECT_EQ(intensity[12], 100);  // 1.5 m gives 198, capped by the Config
  EXPECT_EQ(steady->value("active", 0), 1);
  child.signal(SIGTERM);
  EXPECT_EQ(child.wait_exit(5s), std::optional<int>(0));
  ::close(master);
}

}  // namespace
}  // namespace sov::belt
