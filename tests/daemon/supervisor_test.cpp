// The supervision pieces on their own: heartbeats and deadlines, the single-slot mailbox, the stage
// guard's verdicts, fault-injection parsing, the IMU buffer, the wearer's buttons, systemd notify.

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sov/supervisor/fault_injection.h"
#include "sov/supervisor/heartbeat.h"
#include "sov/supervisor/imu_buffer.h"
#include "sov/supervisor/latest_slot.h"
#include "sov/supervisor/stage_guard.h"
#include "sov/supervisor/systemd_notifier.h"
#include "sov/supervisor/wearer_controls.h"
#include "test_support.h"

namespace sov::supervisor {
namespace {

constexpr TimestampNs kMs = 1'000'000;

TEST(HeartbeatBoard, AThreadPastItsDeadlineIsStalledAndABeatRevivesIt) {
  HeartbeatBoard board(0);
  Heartbeat& a = board.add("capture", 100 * kMs);
  Heartbeat& b = board.add("pipeline", 300 * kMs);
  EXPECT_TRUE(board.stalled(50 * kMs).empty()) << "a thread that has not beaten yet counts from the start";
  EXPECT_EQ(board.stalled(150 * kMs), std::vector<std::string>{"capture"});
  a.beat(150 * kMs);
  EXPECT_TRUE(board.stalled(200 * kMs).empty());
  b.beat(200 * kMs);
  EXPECT_EQ(board.stalled(400 * kMs), std::vector<std::string>{"capture"});
  EXPECT_EQ(board.stalled(501 * kMs), (std::vector<std::string>{"capture", "pipeline"}));
  EXPECT_EQ(a.beats(), 1u);
}

TEST(LatestSlot, TheConsumerGetsTheNewestItemAndTheReplacedOnesAreCounted) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.take(std::chrono::milliseconds(1)).has_value());
  slot.put(1);
  slot.put(2);
  slot.put(3);
  EXPECT_EQ(slot.take(std::chrono::milliseconds(1)), 3);
  EXPECT_EQ(slot.replaced(), 2u);
  EXPECT_FALSE(slot.take(std::chrono::milliseconds(1)).has_value()) << "no queue of old items";
  std::thread producer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    slot.put(7);
  });
  EXPECT_EQ(slot.take(std::chrono::seconds(5)), 7) << "a waiting consumer wakes for a put";
  producer.join();
  slot.close();
  EXPECT_FALSE(slot.take(std::chrono::seconds(5)).has_value()) << "close wakes it for good";
}

TEST(StageGuard, AnOverrunDegradesAndRepeatedFailuresCallForAReset) {
  StageGuard g("pipeline", 10.0, OverrunPolicy::kSkip, 3);
  EXPECT_EQ(g.record(5.0, true).health, Health::kOk);
  EXPECT_EQ(g.record(15.0, true).health, Health::kDegraded);
  EXPECT_FALSE(g.record(5.0, false).reset);
  EXPECT_FALSE(g.record(5.0, false).reset);
  const GuardVerdict third = g.record(5.0, false);
  EXPECT_TRUE(third.reset);
  EXPECT_EQ(third.health, Health::kFault);
  EXPECT_EQ(g.record(5.0, true).health, Health::kOk);
  const GuardSnapshot s = g.snapshot();
  EXPECT_EQ(s.runs, 6u);
  EXPECT_EQ(s.overruns, 1u);
  EXPECT_EQ(s.failures, 3u);
  EXPECT_EQ(s.resets, 1u);
  EXPECT_EQ(s.max_ms, 15.0);
}

TEST(FaultInjection, ParsesThreadAndDelayAndRejectsTheRest) {
  auto i = parse_injection("V", "pipeline@2.5");
  ASSERT_TRUE(i.ok()) << i.error().message;
  EXPECT_EQ(i->thread, "pipeline");
  EXPECT_EQ(i->after_s, 2.5);
  EXPECT_EQ(parse_injection("V", "outputs")->after_s, 0.0);
  auto bad = parse_injection("SOV_DEBUG_INJECT_STALL", "rectify");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("SOV_DEBUG_INJECT_STALL"), std::string::npos);
  EXPECT_FALSE(parse_injection("V", "imu@x").ok());
  EXPECT_FALSE(parse_injection("V", "imu@-1").ok());
  FaultInjection f;
  f.stall = Injection{"imu", 1.0};
  EXPECT_FALSE(f.stall_now("imu", 0.5));
  EXPECT_TRUE(f.stall_now("imu", 1.0));
  EXPECT_FALSE(f.stall_now("capture", 9.0));
  EXPECT_FALSE(f.stall_now("imu", -1.0)) << "before the daemon runs (running_s < 0) nothing is injected";
}

TEST(ImuBuffer, AFrameTakesTheSamplesUpToItsTimeAndTheBufferIsBounded) {
  ImuBuffer buf(4);
  for (TimestampNs t = 1; t <= 6; ++t) buf.push({t, {}, {}});
  EXPECT_EQ(buf.dropped(), 2u);
  const auto a = buf.take(0, 4);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].t, 3);
  EXPECT_EQ(a[1].t, 4);
  const auto b = buf.take(4, 10);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[1].t, 6);
  buf.push({2, {}, {}});  // the source started again (a looping recording)
  EXPECT_EQ(buf.take(0, 2).size(), 1u);
}

TEST(WearerControls, ButtonsChangeModeRangeVolumeAndPause) {
  WearerSettings s;
  auto fx = apply_button({gpio::Button::kMode, gpio::ButtonAction::kPress, 0}, s);
  EXPECT_TRUE(fx.mode_changed);
  EXPECT_EQ(s.mode, config::Mode::kScanning);
  EXPECT_EQ(fx.prompt, audio::Prompt::kModeScanning);
  fx = apply_button({gpio::Button::kMode, gpio::ButtonAction::kLongPress, 0}, s);
  EXPECT_TRUE(fx.range_changed);
  EXPECT_EQ(s.range_m, 10.0);
  (void)apply_button({gpio::Button::kMode, gpio::ButtonAction::kLongPress, 0}, s);
  EXPECT_EQ(s.range_m, 5.0);
  s.volume = 0.95;
  fx = apply_button({gpio::Button::kVolumeUp, gpio::ButtonAction::kPress, 0}, s);
  EXPECT_EQ(s.volume, 1.0) << "clamped";
  fx = apply_button({gpio::Button::kVolumeUp, gpio::ButtonAction::kRepeat, 0}, s);
  EXPECT_FALSE(fx.volume_changed);
  (void)apply_button({gpio::Button::kVolumeDown, gpio::ButtonAction::kRepeat, 0}, s);
  EXPECT_NEAR(s.volume, 0.9, 1e-9);
  fx = apply_button({gpio::Button::kPause, gpio::ButtonAction::kPress, 0}, s);
  EXPECT_TRUE(s.paused);
  (void)apply_button({gpio::Button::kPause, gpio::ButtonAction::kPress, 0}, s);
  EXPECT_FALSE(s.paused);
}

/// systemd's side: a datagram socket the notifier writes to, bound in a fresh folder.
class NotifyReceiver {
 public:
  NotifyReceiver() {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~NotifyReceiver() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool bound() const { return bound_; }
  /// A notifier made with NOTIFY_SOCKET naming this socket and WATCHDOG_USEC = 400 ms.
  std::unique_ptr<SystemdNotifier> notifier() const {
    ::setenv("NOTIFY_SOCKET", path_.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "400000", 1);
    ::unsetenv("WATCHDOG_PID");
    auto n = std::make_unique<SystemdNotifier>();
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    return n;
  }
  /// Every message that is there now.
  std::vector<std::string> read_all() const {
    std::vector<std::string> got;
    char buf[256];
    for (ssize_t r; (r = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT)) > 0;)
      got.emplace_back(buf, static_cast<std::size_t>(r));
    return got;
  }

 private:
  test::TempDir tmp_;
  std::string path_ = (tmp_ / "notify").string();
  int fd_ = -1;
  bool bound_ = false;
};

TEST(SystemdNotifier, SendsReadyStatusAndWatchdogAtHalfTheInterval) {
  NotifyReceiver systemd;
  ASSERT_TRUE(systemd.bound());
  const auto notifier = systemd.notifier();
  SystemdNotifier& n = *notifier;
  ASSERT_TRUE(n.ping_interval().has_value());
  EXPECT_EQ(n.ping_interval()->count(), 200000);
  n.ready("running");
  EXPECT_TRUE(n.ping_if_due(1000 * kMs));
  EXPECT_FALSE(n.ping_if_due(1100 * kMs)) << "not before half of WATCHDOG_USEC";
  EXPECT_TRUE(n.ping_if_due(1200 * kMs));
  EXPECT_THAT(systemd.read_all(),
              ::testing::ElementsAre("READY=1\nSTATUS=running", "WATCHDOG=1", "WATCHDOG=1"));
  EXPECT_EQ(n.pings(), 2u);
  EXPECT_EQ(n.busy(), 0u);
}

/// A systemd that does not read (its queue full: PID 1 busy) never blocks the supervisor: READY=1,
/// STOPPING=1 and the latest STATUS= wait and go out in order once it reads again; pings that could
/// not go out are not counted as pings.
TEST(SystemdNotifier, AFullQueueNeverBlocksAndWhatWaitsGoesOutInOrder) {
  NotifyReceiver systemd;
  ASSERT_TRUE(systemd.bound());
  const auto notifier = systemd.notifier();
  SystemdNotifier& n = *notifier;
  // Fill the receiver's queue (net.unix.max_dgram_qlen, 10 by default, or its buffer) with pings.
  TimestampNs t = 1000 * kMs;
  int sent = 0;
  for (int i = 0; i < 10000 && n.busy() == 0; ++i, t += 200 * kMs) sent += n.ping_if_due(t) ? 1 : 0;
  ASSERT_GT(n.busy(), 0u) << "the queue never filled";
  EXPECT_EQ(n.pings(), static_cast<std::uint64_t>(sent));
  n.ready("booting done");
  for (int i = 0; i < 100; ++i) n.status("status " + std::to_string(i));
  n.stopping();
  EXPECT_FALSE(n.ping_if_due(t + 1000 * kMs)) << "no room, and READY=1 still waits";
  EXPECT_EQ(n.pings(), static_cast<std::uint64_t>(sent));
  EXPECT_EQ(n.waiting(), 3u) << "READY, the latest STATUS, STOPPING";
  // systemd reads again.
  EXPECT_EQ(systemd.read_all().size(), static_cast<std::size_t>(sent)) << "every counted ping went out";
  n.flush();
  EXPECT_THAT(systemd.read_all(),
              ::testing::ElementsAre("READY=1\nSTATUS=booting done", "STATUS=status 99", "STOPPING=1"));
  EXPECT_EQ(n.waiting(), 0u);
  EXPECT_EQ(n.failures(), 0u);
}

TEST(SystemdNotifier, WithoutANotifySocketEverythingIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  ::setenv("WATCHDOG_USEC", "400000", 1);
  SystemdNotifier n;
  ::unsetenv("WATCHDOG_USEC");
  n.ready("running");
  n.status("degraded");
  EXPECT_FALSE(n.ping_if_due(1000 * kMs));
  n.stopping();
  EXPECT_EQ(n.waiting(), 0u);
  EXPECT_EQ(n.pings(), 0u);
  EXPECT_EQ(n.busy(), 0u);
}

}  // namespace
}  // namespace sov::supervisor
