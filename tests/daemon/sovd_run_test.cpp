// `sovd run`, the real binary, on a playback source under a real NOTIFY_SOCKET listener, as systemd
// runs it: READY=1, then WATCHDOG=1 at half of WATCHDOG_USEC; an injected stall stops the pings
// within one watchdog period; an injected overrun shows "degraded" in the scene log; a bad
// configuration and a missing calibration each give a clear message and a safe start; the belt
// (sov-belt-sim on a pty) follows the daemon's state and its loss and return are logged; the console's
// `selftest` prints its checks and `restart` exits with the restart code.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "sim_log.hpp"
#include "test_support.h"

extern char** environ;

namespace sov {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::size_t count_lines(const std::filesystem::path& file) {
  const std::string text = test::read_text(file);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

/// Waits (at most `timeout_s`) until `file` has `lines` lines; the daemon flushes each scene line.
bool wait_for_lines(const std::filesystem::path& file, std::size_t lines, int timeout_s) {
  for (int i = 0; i < timeout_s * 10; ++i) {
    if (count_lines(file) >= lines) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

/// systemd's end of sd_notify: a datagram socket that a thread reads as it fills, as PID 1 does;
/// every message with the time it arrived.
class NotifyListener {
 public:
  struct Message {
    Clock::time_point at;
    std::string text;
  };

  explicit NotifyListener(std::string path) : path_(std::move(path)) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    if (bound_) reader_ = std::thread([this] { read_loop(); });
  }
  ~NotifyListener() {
    stop_ = true;
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool bound() const { return bound_; }
  const std::string& path() const { return path_; }

  /// Waits until `pred` holds for a message that arrived since the last wait, or `timeout_s` passes;
  /// true if it held.
  template <typename Pred>
  bool wait_for(Pred pred, double timeout_s) {
    const auto until =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
    std::unique_lock lock(mutex_);
    for (;;) {
      for (; checked_ < messages_.size(); ++checked_) {
        if (pred(messages_[checked_])) {
          ++checked_;
          return true;
        }
      }
      if (arrived_.wait_until(lock, until) == std::cv_status::timeout && checked_ == messages_.size())
        return false;
    }
  }
  /// Lets `seconds` pass (the messages keep arriving meanwhile and afterwards).
  void collect(double seconds) {
    (void)wait_for([](const Message&) { return false; }, seconds);
  }
  std::vector<Clock::time_point> pings_between(Clock::time_point a, Clock::time_point b) const {
    std::lock_guard lock(mutex_);
    std::vector<Clock::time_point> out;
    for (const auto& m : messages_) {
      if (m.text.find("WATCHDOG=1") != std::string::npos && m.at >= a && m.at < b) out.push_back(m.at);
    }
    return out;
  }
  bool saw(const std::string& text) const {
    std::lock_guard lock(mutex_);
    for (const auto& m : messages_) {
      if (m.text.find(text) != std::string::npos) return true;
    }
    return false;
  }

 private:
  void read_loop() {
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) continue;
      {
        std::lock_guard lock(mutex_);
        messages_.push_back({Clock::now(), std::string(buf, static_cast<std::size_t>(n))});
      }
      arrived_.notify_all();
    }
  }

  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::vector<Message> messages_;
  std::size_t checked_ = 0;  // messages wait_for has looked at
  std::atomic<bool> stop_{false};
  std::thread reader_;
};

/// `sovd run` as a child process with its own environment; stderr goes to a file.
class SovdProcess {
 public:
  SovdProcess(const std::vector<std::string>& args, const std::vector<std::string>& env,
              const std::filesystem::path& stderr_file) {
    std::vector<std::string> argv_s = {(test::bin_dir() / "sovd").string(), "run"};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e) {
      const std::string kv = *e;
      if (kv.rfind("NOTIFY_SOCKET=", 0) == 0 || kv.rfind("WATCHDOG_", 0) == 0 ||
          kv.rfind("SOV_DEBUG_", 0) == 0 || kv.rfind("JOURNAL_STREAM=", 0) == 0)
        continue;
      env_s.push_back(kv);
    }
    env_s.insert(env_s.end(), env.begin(), env.end());
    std::vector<char*> envp;
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 2, stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    started_ = ::posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), envp.data()) == 0;
    posix_spawn_file_actions_destroy(&fa);
  }
  ~SovdProcess() {
    if (started_ && !reaped_) {
      ::kill(pid_, SIGKILL);
      (void)::waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return started_; }
  bool running() {
    if (reaped_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      reaped_ = true;
      exit_code_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
      how_ = WIFEXITED(st) ? "exited with " + std::to_string(WEXITSTATUS(st))
                           : "killed by signal " + std::to_string(WTERMSIG(st));
    }
    return !reaped_;
  }
  /// SIGTERM, then waits (at most 20 s) for the exit code (-1: killed by a signal or still running,
  /// `how()` says which).
  int terminate() {
    if (!reaped_) {
      ::kill(pid_, SIGTERM);
      for (int i = 0; i < 400 && running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!reaped_) how_ = "still running 20 s after SIGTERM";
    }
    return exit_code_;
  }
  /// How the process ended, for failure messages.
  const std::string& how() const { return how_; }

 private:
  pid_t pid_ = -1;
  bool started_ = false;
  bool reaped_ = false;
  int exit_code_ = -1;
  std::string how_ = "running";
};

class SovdRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    rec_dir_ = new test::TempDir();
    const auto r = test::run_command((test::bin_dir() / "sov-sim").string() +
                                         " --scenario boxes_and_poles --seed 3 --frames 30 --width 320 "
                                         "--height 180 --threads 1 --out " +
                                         (*rec_dir_ / "rec").string(),
                                     rec_dir_->path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete rec_dir_;
    rec_dir_ = nullptr;
  }

  std::filesystem::path rec() const { return *rec_dir_ / "rec"; }

  /// A configuration for the playback recording; `extra` lines go at the top, `console` in [console].
  std::filesystem::path write_config(const std::string& extra = "", const std::string& calibration = "",
                                     const std::string& console = "port = \"\"",
                                     const std::string& belt = "none") {
    const auto file = tmp_ / "sovd.toml";
    test::write_text(file, "calibration = \"" +
                               (calibration.empty() ? (rec() / "calib.yaml").string() : calibration) +
                               "\"\n" + extra + "\n[camera]\nsource = \"playback:" + rec().string() +
                               "\"\n[imu]\nsource = \"playback\"\n[belt]\nspec = \"" + belt +
                               "\"\n[audio]\n"
                               "sink = \"null\"\n[gpio]\nchip = \"\"\n[console]\n" +
                               console +
                               "\n"
                               "[supervision]\nstage_stall_ms = " +
                               std::to_string(stage_stall_ms_) + "\ndevice_wait_ms = 10000\n");
    return file;
  }

  /// The pipeline's stall limit in the configuration: 500 ms, times the run's slowdown (an emulated
  /// run's frames take hundreds of ms) except where a test is about stalls.
  int stage_stall_ms_ = 500 * test::time_scale();

  std::vector<std::string> notify_env(const NotifyListener& l, int watchdog_usec) const {
    return {"NOTIFY_SOCKET=" + l.path(), "WATCHDOG_USEC=" + std::to_string(watchdog_usec)};
  }

  static bool is_ready(const NotifyListener::Message& m) {
    return m.text.find("READY=1") != std::string::npos;
  }

  /// Writes the time from start to READY=1 as the daemon logged it, for the note.
  void report_ready_time(const std::string& err) const {
    const auto at = err.find("ready after");
    if (at != std::string::npos)
      std::printf("[ sovd run ] %s\n", err.substr(at, err.find('\n', at) - at).c_str());
  }

  static test::TempDir* rec_dir_;
  test::TempDir tmp_;
};

test::TempDir* SovdRun::rec_dir_ = nullptr;

TEST_F(SovdRun, SendsReadyThenWatchdogPingsAtHalfTheWatchdogInterval) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  SovdProcess sovd({"--config", write_config().string(), "--scene-log", (tmp_ / "scene.jsonl").string()},
                   notify_env(notify, 1'000'000), tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  const auto spawned = Clock::now();
  ASSERT_TRUE(notify.wait_for(is_ready, 60.0)) << test::read_text(tmp_ / "stderr.txt");
  const auto ready = Clock::now();
  std::printf("[ sovd run ] READY=1 %.2f s after spawn (test's clock)\n", seconds_between(spawned, ready));
  notify.collect(4.0);
  // WATCHDOG_USEC = 1 s: a ping every 0.5 s, 8 in 4 s; a generous bound for a loaded machine.
  const auto pings = notify.pings_between(ready, ready + std::chrono::seconds(4));
  EXPECT_GE(pings.size(), 6u);
  EXPECT_LE(pings.size(), 10u);
  for (std::size_t i = 1; i < pings.size(); ++i)
    EXPECT_LT(seconds_between(pings[i - 1], pings[i]), 1.0) << "never a full WATCHDOG_USEC between two pings";
  EXPECT_EQ(sovd.terminate(), 0) << sovd.how();
  const std::string err = test::read_text(tmp_ / "stderr.txt");
  report_ready_time(err);
  EXPECT_NE(err.find("watchdog ping every 500 ms"), std::string::npos) << err;
  const std::string log = test::read_text(tmp_ / "scene.jsonl");
  EXPECT_NE(log.find("\"health\""), std::string::npos) << "the scene log has the replay's format";
}

TEST_F(SovdRun, AnInjectedStallStopsThePingsWithinOneWatchdogPeriod) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  constexpr double kStallAfterS = 2.0;
  constexpr double kWatchdogS = 2.0;
  auto env = notify_env(notify, 2'000'000);
  env.push_back("SOV_DEBUG_INJECT_STALL=pipeline@2");
  stage_stall_ms_ = 500;  // found within a quarter of the watchdog period, however slow the run
  SovdProcess sovd({"--config", write_config().string()}, env, tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  ASSERT_TRUE(notify.wait_for(is_ready, 60.0)) << test::read_text(tmp_ / "stderr.txt");
  const auto ready = Clock::now();
  notify.collect(kStallAfterS + 2 * kWatchdogS + 1.0);
  const auto stall =
      ready + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kStallAfterS));
  EXPECT_FALSE(notify.pings_between(ready, stall).empty()) << "pings before the stall";
  const auto one_period =
      stall + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kWatchdogS));
  EXPECT_TRUE(notify.pings_between(one_period, Clock::now()).empty())
      << "no ping later than one watchdog period after the stall";
  EXPECT_TRUE(notify.saw("STATUS=stalled: pipeline"));
  EXPECT_TRUE(sovd.running()) << "the daemon does not exit by itself: systemd's watchdog restarts it";
  EXPECT_EQ(sovd.terminate(), 0) << sovd.how();
  const std::string err = test::read_text(tmp_ / "stderr.txt");
  EXPECT_NE(err.find("thread pipeline stalled"), std::string::npos) << err;
}

/// The technician's end of the console: a pty master; the daemon opens the slave.
class PtyTerminal {
 public:
  PtyTerminal() {
    fd_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (fd_ < 0 || ::grantpt(fd_) != 0 || ::unlockpt(fd_) != 0) return;
    if (const char* s = ::ptsname(fd_)) slave_ = s;
  }
  ~PtyTerminal() {
    if (fd_ >= 0) ::close(fd_);
  }
  const std::string& slave() const { return slave_; }
  /// Types a line and returns what came back until `expect` appears (or 10 s pass).
  std::string command(const std::string& line, const std::string& expect) {
    const std::string typed = line + "\r";
    if (::write(fd_, typed.data(), typed.size()) != static_cast<ssize_t>(typed.size())) return {};
    std::string got;
    const auto until = Clock::now() + std::chrono::seconds(10);
    while (got.find(expect) == std::string::npos && Clock::now() < until) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      char buf[1024];
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n > 0) got.append(buf, static_cast<std::size_t>(n));
    }
    return got;
  }

 private:
  int fd_ = -1;
  std::string slave_;
};

TEST_F(SovdRun, AnInjectedOverrunShowsDegradedInTheSceneLogAndTheConsoleAndThePingsGoOn) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  auto env = notify_env(notify, 2'000'000);
  env.push_back("SOV_DEBUG_INJECT_OVERRUN=pipeline");
  PtyTerminal term;
  ASSERT_FALSE(term.slave().empty());
  SovdProcess sovd({"--config", write_config("", "", "port = \"" + term.slave() + "\"").string(),
                    "--scene-log", (tmp_ / "scene.jsonl").string()},
                   env, tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  ASSERT_TRUE(notify.wait_for(is_ready, 60.0)) << test::read_text(tmp_ / "stderr.txt");
  const auto ready = Clock::now();
  notify.collect(3.0);
  // Six more scenes (a slow machine or an emulated run takes longer than 3 s for them).
  const std::size_t at_ready = count_lines(tmp_ / "scene.jsonl");
  EXPECT_TRUE(wait_for_lines(tmp_ / "scene.jsonl", at_ready + 6, 120))
      << test::read_text(tmp_ / "stderr.txt");
  EXPECT_GE(notify.pings_between(ready, Clock::now()).size(), 2u) << "an overrun degrades, it does not stall";
  // The console's stages: the pipeline line ends in "degraded" with its overruns counted.
  const std::string stages = term.command("stages", "outputs");
  const auto at = stages.find("\npipeline ");
  ASSERT_NE(at, std::string::npos) << stages;
  const std::string pipeline_line = stages.substr(at + 1, stages.find('\n', at + 1) - at - 1);
  EXPECT_NE(pipeline_line.find("degraded"), std::string::npos) << pipeline_line;
  EXPECT_EQ(sovd.terminate(), 0) << sovd.how();
  const std::string log = test::read_text(tmp_ / "scene.jsonl");
  std::vector<std::string> lines;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 5u) << test::read_text(tmp_ / "stderr.txt");
  // The injection starts at READY; the frames processed while booting may be ok, the last ones are not.
  for (std::size_t i = lines.size() - 5; i < lines.size(); ++i)
    EXPECT_NE(lines[i].find("\"health\":\"degraded\""), std::string::npos) << lines[i];
}

TEST_F(SovdRun, ABadConfigurationIsNamedWithItsLineAndTheDaemonStartsOnTheDefaults) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  const auto cfg = write_config("frobnicate = 3");
  SovdProcess sovd({"--config", cfg.string()}, notify_env(notify, 2'000'000), tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  // The defaults name a camera this machine does not have: the daemon waits for it, pinging.
  EXPECT_TRUE(notify.wait_for(
      [](const NotifyListener::Message& m) { return m.text == "STATUS=self-test: waiting for the camera"; },
      30.0));
  notify.collect(2.0);
  EXPECT_TRUE(sovd.running()) << "a bad file is never a silent stop";
  EXPECT_FALSE(notify.saw("READY=1"));
  EXPECT_TRUE(notify.saw("WATCHDOG=1")) << "waiting for a device is not a stall";
  EXPECT_EQ(sovd.terminate(), 0) << sovd.how();
  const std::string err = test::read_text(tmp_ / "stderr.txt");
  EXPECT_NE(err.find(cfg.string() + ":2: frobnicate: unknown key"), std::string::npos) << err;
  EXPECT_NE(err.find("running on the built-in defaults"), std::string::npos) << err;
}

TEST_F(SovdRun, AMissingCalibrationIsReportedAndThePlaybackRecordingsOwnIsUsed) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  const std::string missing = (tmp_ / "no-such-calib.yaml").string();
  SovdProcess sovd(
      {"--config", write_config("", missing).string(), "--scene-log", (tmp_ / "scene.jsonl").string()},
      notify_env(notify, 2'000'000), tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  ASSERT_TRUE(notify.wait_for(is_ready, 60.0)) << test::read_text(tmp_ / "stderr.txt");
  notify.collect(1.5);
  EXPECT_EQ(sovd.terminate(), 0) << sovd.how();
  const std::string err = test::read_text(tmp_ / "stderr.txt");
  EXPECT_NE(err.find("calibration: "), std::string::npos);
  EXPECT_NE(err.find(missing), std::string::npos) << err;
  EXPECT_NE(err.find("using the playback recording's " + (rec() / "calib.yaml").string()), std::string::npos)
      << err;
  EXPECT_FALSE(test::read_text(tmp_ / "scene.jsonl").empty()) << "the pipeline runs on the fallback";
}

TEST_F(SovdRun, ATechnicianUsesTheConsoleOverAPseudoTerminal) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  PtyTerminal term;
  ASSERT_FALSE(term.slave().empty());
  const auto cfg = write_config("recordings_dir = \"" + (tmp_ / "recordings").string() + "\"", "",
                                "port = \"" + term.slave() + "\"\npin = \"4321\"");
  SovdProcess sovd({"--config", cfg.string()}, notify_env(notify, 2'000'000), tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  ASSERT_TRUE(notify.wait_for(is_ready, 60.0)) << test::read_text(tmp_ / "stderr.txt");
  notify.collect(1.0);
  EXPECT_NE(term.command("help", "restart").find("status"), std::string::npos);
  const std::string status = term.command("status", "health");
  // running, or degraded when the last frame overran its budget on a loaded machine
  EXPECT_TRUE(status.find("phase running") != std::string::npos ||
              status.find("phase degraded") != std::string::npos)
      << status;
  const std::string stages = term.command("stages", "outputs");
  EXPECT_NE(stages.find("pipeline"), std::string::npos) << stages;
  const std::string calib = term.command("calib", "baseline");
  EXPECT_NE(calib.find("calib.yaml"), std::string::npos) << calib;
  // The simulator's rig is exactly rectified: the check on the live (played back) frames is good.
  const std::string check = term.command("calib check", "residual");
  EXPECT_NE(check.find("verdict: good"), std::string::npos) << check;
  const std::string refused = term.command("set audio.volume 0.4", "PIN");
  EXPECT_NE(refused.find("locked"), std::string::npos) << refused;
  EXPECT_EQ(test::read_text(cfg).find("volume = 0.4"), std::string::npos)
      << "nothing written without the PIN";
  (void)term.command("pin 4321", "sovd> ");
  (void)term.command("set audio.volume 0.4", "saved");
  for (int i = 0; i < 50 && test::read_text(cfg).find("volume = 0.4") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NE(test::read_text(cfg).find("volume = 0.4"), std::string::npos) << test::read_text(cfg);
  const std::string started = term.command("record start", "recording to");
  EXPECT_NE(started.find("recording to " + (tmp_ / "recordings").string()), std::string::npos) << started;
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const std::string stopped = term.command("record stop", "stopped:");
  EXPECT_NE(stopped.find("frames)"), std::string::npos) << stopped;
  EXPECT_EQ(sovd.terminate(), 0) << sovd.how() << "\n" << test::read_text(tmp_ / "stderr.txt");
  std::filesystem::path recorded;
  for (const auto& e : std::filesystem::directory_iterator(tmp_ / "recordings")) recorded = e.path();
  ASSERT_FALSE(recorded.empty());
  const auto replay =
      test::run_command((test::bin_dir() / "sovd").string() + " replay " + recorded.string(), tmp_.path());
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(replay.err.find(" frames in "), std::string::npos) << replay.err;
}

/// sov-belt-sim on a pty, reached through `link` (a symlink the daemon's serial spec names, so that a
/// restarted belt on a new pty is the same port to the daemon).
struct BeltSim {
  explicit BeltSim(const std::filesystem::path& link)
      : child({(test::bin_dir() / "sov-belt-sim").string(), "--pty", "--actuators", "8", "--exit-after-ms",
               "120000"}),
        log{child, {}} {
    const auto first = child.read_line(Clock::now() + std::chrono::seconds(10));
    if (!first || first->rfind("pty /dev/", 0) != 0) return;
    std::filesystem::remove(link);
    std::filesystem::create_symlink(first->substr(4), link);
    ok = true;
  }
  /// Waits (generously) for an accepted heartbeat announcing `state`.
  bool heartbeat(const std::string& state, int timeout_s) {
    return log
        .wait_for(std::chrono::seconds(timeout_s),
                  [&](const test::json& j) {
                    return j.value("event", "") == "rx" && j.value("type", "") == "heartbeat" &&
                           j.value("outcome", "") == "accepted" && j.value("host_state", "") == state;
                  })
        .has_value();
  }
  /// Waits for the actuators to play `pattern` on some actuator.
  bool plays(const std::string& pattern, int timeout_s) {
    return log
        .wait_for(std::chrono::seconds(timeout_s),
                  [&](const test::json& j) {
                    if (j.value("event", "") != "actuators" || !j.contains("pattern")) return false;
                    for (const auto& p : j.at("pattern"))
                      if (p.is_string() && p.get<std::string>() == pattern) return true;
                    return false;
                  })
        .has_value();
  }
  test::ChildProcess child;
  test::SimLog log;
  bool ok = false;
};

bool wait_for_text(const std::filesystem::path& file, const std::string& text, int timeout_s) {
  for (int i = 0; i < timeout_s * 10; ++i) {
    if (test::read_text(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

TEST_F(SovdRun, TheBeltFollowsTheDaemonAndItsLossAndReturnAreAnnounced) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  const auto port = tmp_ / "belt";
  auto belt = std::make_unique<BeltSim>(port);
  ASSERT_TRUE(belt->ok) << "sov-belt-sim gave no pty";
  auto env = notify_env(notify, 2'000'000);
  env.push_back("SOV_DEBUG_INJECT_STALL=imu@3");  // a device lost mid-walk: Degraded on the belt
  const auto cfg = write_config("", "", "port = \"\"", "serial:" + port.string());
  SovdProcess sovd({"--config", cfg.string()}, env, tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  const auto err = [&] { return test::read_text(tmp_ / "stderr.txt"); };
  // Starting while it boots (the heartbeats begin before READY), Running after READY, then Degraded.
  EXPECT_TRUE(belt->heartbeat("starting", 30)) << err();
  ASSERT_TRUE(notify.wait_for(is_ready, 60.0)) << err();
  EXPECT_TRUE(belt->heartbeat("running", 30)) << err();
  EXPECT_TRUE(belt->plays("ready", 10)) << "Starting -> Running: the belt's ready cue";
  EXPECT_TRUE(belt->heartbeat("degraded", 30)) << err();
  // The belt dies: logged (and spoken); the daemon keeps running.
  belt.reset();
  EXPECT_TRUE(wait_for_text(tmp_ / "stderr.txt", "belt disconnected", 30)) << err();
  EXPECT_TRUE(sovd.running());
  // A belt on the port again: logged, and its first heartbeats already carry the current state.
  belt = std::make_unique<BeltSim>(port);
  ASSERT_TRUE(belt->ok);
  EXPECT_TRUE(wait_for_text(tmp_ / "stderr.txt", "belt connected", 30)) << err();
  EXPECT_TRUE(belt->heartbeat("degraded", 30)) << err();
  EXPECT_EQ(sovd.terminate(), 0) << sovd.how() << "\n" << err();
  EXPECT_TRUE(belt->heartbeat("stopping", 10)) << "the last heartbeat says Stopping";
}

TEST_F(SovdRun, TheConsoleRerunsTheSelfTestAndRestartsTheDaemonWithTheRestartExitCode) {
  NotifyListener notify((tmp_ / "notify").string());
  ASSERT_TRUE(notify.bound());
  PtyTerminal term;
  ASSERT_FALSE(term.slave().empty());
  const auto port = tmp_ / "belt";
  BeltSim belt(port);
  ASSERT_TRUE(belt.ok);
  const auto cfg =
      write_config("", "", "port = \"" + term.slave() + "\"\npin = \"4321\"", "serial:" + port.string());
  SovdProcess sovd({"--config", cfg.string()}, notify_env(notify, 2'000'000), tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  ASSERT_TRUE(notify.wait_for(is_ready, 60.0)) << test::read_text(tmp_ / "stderr.txt");
  const std::string selftest = term.command("selftest", "selftest: ");
  for (const char* check : {"camera: pass", "imu: pass", "belt: pass", "calibration: pass"})
    EXPECT_NE(selftest.find(check), std::string::npos) << check << " in\n" << selftest;
  // `sensors` lists the belt link as a device with its counters.
  const std::string sensors = term.command("sensors", "heartbeats_sent");
  EXPECT_NE(sensors.find("belt"), std::string::npos) << sensors;
  EXPECT_NE(term.command("restart", "PIN").find("locked"), std::string::npos) << "restart needs the PIN";
  EXPECT_TRUE(sovd.running());
  (void)term.command("pin 4321", "sovd> ");
  EXPECT_NE(term.command("restart", "restarting").find("restarting"), std::string::npos);
  for (int i = 0; i < 400 && sovd.running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  // 75: non-zero, so systemd's Restart=on-failure starts it again (systemd/sovd.service).
  EXPECT_EQ(sovd.terminate(), 75) << sovd.how() << "\n" << test::read_text(tmp_ / "stderr.txt");
}

TEST_F(SovdRun, AnUnknownInjectionIsABadCommandLine) {
  SovdProcess sovd({"--config", write_config().string()}, {"SOV_DEBUG_INJECT_STALL=rectify"},
                   tmp_ / "stderr.txt");
  ASSERT_TRUE(sovd.started());
  for (int i = 0; i < 200 && sovd.running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(sovd.terminate(), 2) << sovd.how();
  EXPECT_NE(test::read_text(tmp_ / "stderr.txt").find("unknown thread 'rectify'"), std::string::npos);
}

}  // namespace
}  // namespace sov
