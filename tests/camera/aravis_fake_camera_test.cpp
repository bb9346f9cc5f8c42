// The Aravis backend against Aravis's own GigE Vision simulator, arv-fake-gv-camera-0.8, started
// on the loopback interface: discovery, capture, exposure and gain, a stalled camera, recovery
// after the camera comes back, pairing two cameras, and the error for a camera that is not there.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <string_view>
#include <thread>

#include "sov/camera/aravis_source.h"
#include "sov/camera/factory.h"

namespace sov::camera {
namespace {

using device::DeviceState;
using namespace std::chrono_literals;

constexpr const char* kFakeBinary = "arv-fake-gv-camera-0.8";

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = dirs.find(':', start);
    const std::string dir =
        dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return {};
}

// True when a GigE Vision device answers a GVCP discovery on 127.0.0.1:3956 within `wait`.
bool answers_discovery(std::chrono::milliseconds wait) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(3956);
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // GVCP header: key 0x42, flags (ack required), DISCOVERY_CMD 0x0002, length 0, request id 1.
  const std::array<unsigned char, 8> cmd = {0x42, 0x01, 0x00, 0x02, 0x00, 0x00, 0x00, 0x01};
  bool ok = ::sendto(fd, cmd.data(), cmd.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
            static_cast<ssize_t>(cmd.size());
  if (ok) {
    pollfd p{fd, POLLIN, 0};
    std::array<unsigned char, 512> ack{};
    ok = ::poll(&p, 1, static_cast<int>(wait.count())) == 1 && ::recv(fd, ack.data(), ack.size(), 0) >= 8 &&
         ack[2] == 0x00 && ack[3] == 0x03;  // DISCOVERY_ACK
  }
  ::close(fd);
  return ok;
}

// One arv-fake-gv-camera-0.8 process on 127.0.0.1 with the given serial number.
class FakeGvCamera {
 public:
  /// `lost_per_thousand`: GVSP packets the fake camera drops (its -r option).
  FakeGvCamera(std::string binary, std::string serial, int lost_per_thousand = 0)
      : binary_(std::move(binary)), serial_(std::move(serial)), lost_(std::to_string(lost_per_thousand)) {}
  ~FakeGvCamera() { stop(); }
  FakeGvCamera(const FakeGvCamera&) = delete;
  FakeGvCamera& operator=(const FakeGvCamera&) = delete;

  std::string device_id() const { return "Aravis-Fake-" + serial_; }

  // Starts it and waits (bounded) until it answers discovery; a message says why not.
  ::testing::AssertionResult start() {
    pid_ = ::fork();
    if (pid_ < 0) return ::testing::AssertionFailure() << "fork failed";
    if (pid_ == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      if (null >= 0) {
        ::dup2(null, STDOUT_FILENO);
        ::dup2(null, STDERR_FILENO);
      }
      ::execl(binary_.c_str(), binary_.c_str(), "-i", "127.0.0.1", "-s", serial_.c_str(), "-r", lost_.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    for (int i = 0; i < 50; ++i) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return ::testing::AssertionFailure() << binary_ << " -i 127.0.0.1 exited at once (status " << status
                                             << "; is port 3956 on 127.0.0.1 taken?)";
      }
      if (answers_discovery(100ms)) return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << binary_ << " did not answer discovery on 127.0.0.1 within 5 s";
  }

  void stop() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;
        return;
      }
      std::this_thread::sleep_for(20ms);
    }
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  std::string binary_;
  std::string serial_;
  std::string lost_;
  pid_t pid_ = -1;
};

// The fake camera listens on the one GVCP port of 127.0.0.1: tests that start one (in this or
// any other process, e.g. ctest -j) take turns through a lock file.
class AravisFakeCameraTest : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = find_on_path(kFakeBinary);
    if (binary_.empty()) GTEST_SKIP() << kFakeBinary << " not found on PATH (Debian package aravis-tools)";
    lock_fd_ = ::open("/tmp/sov-aravis-fake-gv.lock", O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    ASSERT_GE(lock_fd_, 0);
    ASSERT_EQ(::flock(lock_fd_, LOCK_EX), 0);
  }
  void TearDown() override {
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }

  std::string serial(const char* tag) const { return std::string("SOV") + tag + std::to_string(::getpid()); }

  static ::testing::AssertionResult start_source(AravisSource& source) {
    const Status s = source.start();
    if (s) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << s.error().message;
  }

  static AravisOptions options_for(std::vector<std::string> ids) {
    AravisOptions o;
    o.device_ids = std::move(ids);
    o.settings.width = 320;
    o.settings.height = 240;
    o.settings.fps = 15.0;
    // SOV_ARAVIS_PACKET_SOCKET=0 (the aarch64 test preset: qemu-user has no packet ring) takes the
    // plain UDP socket.
    const char* packet_socket = std::getenv("SOV_ARAVIS_PACKET_SOCKET");
    o.packet_socket = packet_socket == nullptr || std::string_view(packet_socket) != "0";
    return o;
  }

  // Up to `count` pairs, each next() waiting `timeout`, giving up after `max_calls` calls.
  static std::vector<CapturedPair> capture(AravisSource& source, int count, int max_calls,
                                           std::chrono::milliseconds timeout) {
    std::vector<CapturedPair> pairs;
    for (int i = 0; i < max_calls && static_cast<int>(pairs.size()) < count; ++i) {
      Result<CapturedPair> p = source.next(timeout);
      if (p) {
        pairs.push_back(std::move(*p));
      } else {
        EXPECT_EQ(p.error().code, ErrorCode::kTimeout) << p.error().message;
      }
    }
    return pairs;
  }

  static void expect_well_formed(const std::vector<CapturedPair>& pairs) {
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      EXPECT_EQ(pairs[i].left.size(), cv::Size(320, 240));
      EXPECT_EQ(pairs[i].right.size(), cv::Size(320, 240));
      EXPECT_EQ(pairs[i].left.type(), CV_8UC1);
      EXPECT_EQ(pairs[i].right.type(), CV_8UC1);
      EXPECT_GT(pairs[i].t, 0);
      EXPECT_LE(pairs[i].t, monotonic_now_ns());
      if (i > 0) {
        EXPECT_GT(pairs[i].t, pairs[i - 1].t);
        EXPECT_GT(pairs[i].sequence, pairs[i - 1].sequence);
      }
    }
  }

  std::string binary_;
  int lock_fd_ = -1;
};

// The receive path without the packet ring (AravisOptions::packet_socket = false): whole frames too.
TEST_F(AravisFakeCameraTest, StreamsThroughAPlainUdpSocket) {
  FakeGvCamera fake(binary_, serial("U"));
  ASSERT_TRUE(fake.start());
  AravisOptions o = options_for({fake.device_id()});
  o.packet_socket = false;
  AravisSource source(o);
  ASSERT_TRUE(start_source(source));
  // A frame is ~110 datagrams; without the ring a loaded machine loses some of them, so frames come
  // incomplete now and then (1 of 5 whole once in a CI-like run with another suite beside it): the
  // path is shown to deliver whole, well-formed pairs, not at which rate.
  std::vector<CapturedPair> pairs = capture(source, 2, 60, 500ms);
  ASSERT_EQ(pairs.size(), 2u) << device::format_device_status(source.status(), monotonic_now_ns());
  expect_well_formed(pairs);
  source.stop();
}

TEST_F(AravisFakeCameraTest, CapturesStallsAndRecoversWhenTheCameraReturns) {
  FakeGvCamera fake(binary_, serial("R"));
  ASSERT_TRUE(fake.start());
  AravisSource source(options_for({fake.device_id()}));
  ASSERT_TRUE(start_source(source));
  EXPECT_NEAR(source.frame_rate(), 15.0, 0.01);

  std::vector<CapturedPair> pairs = capture(source, 10, 40, 500ms);
  ASSERT_EQ(pairs.size(), 10u);
  expect_well_formed(pairs);
  device::DeviceStatus st = source.status();
  EXPECT_EQ(st.state, DeviceState::kStreaming);
  EXPECT_EQ(st.backend, "aravis:" + fake.device_id());
  EXPECT_EQ(st.counter("frames"), 10u);
  EXPECT_EQ(st.counter("reopens"), 0u);
  EXPECT_NE(st.details.find("Mono8 640x240"), std::string::npos) << st.details;

  // The fake camera has ExposureTimeAbs and GainRaw; the source finds them.
  ASSERT_TRUE(source.set_exposure_us(5000.0).ok());
  ASSERT_TRUE(source.set_gain(3.0).ok());
  ASSERT_TRUE(source.exposure_us().ok());
  EXPECT_DOUBLE_EQ(*source.exposure_us(), 5000.0);
  EXPECT_DOUBLE_EQ(*source.gain(), 3.0);

  // The camera vanishes: stalled within 2 frame periods (133 ms), i.e. before 5 calls of 100 ms
  // (frames already in the buffers may come first).
  fake.stop();
  int calls = 0;
  while (source.status().state != DeviceState::kStalled && calls < 5) {
    Result<CapturedPair> p = source.next(100ms);
    if (p) pairs.push_back(std::move(*p));  // still in the buffers when the camera went
    ++calls;
  }
  ASSERT_EQ(source.status().state, DeviceState::kStalled) << "after " << calls << " calls";
  std::cout << "stalled after " << calls
            << " next(100ms) calls: " << device::format_device_status(source.status(), monotonic_now_ns())
            << '\n';
  EXPECT_EQ(source.status().counter("stalls"), 1u);
  EXPECT_EQ(source.status().health(), Health::kDegraded);

  // The next call starts the recovery; closing a lost GigE camera takes Aravis seconds, which
  // runs in the background: next() still returns within its timeout (bounded generously here).
  const auto before = std::chrono::steady_clock::now();
  Result<CapturedPair> during = source.next(100ms);
  EXPECT_LT(std::chrono::steady_clock::now() - before, 2s);
  ASSERT_FALSE(during.ok());
  EXPECT_EQ(during.error().code, ErrorCode::kTimeout) << during.error().message;
  const DeviceState recovering = source.status().state;
  EXPECT_TRUE(recovering == DeviceState::kOpening || recovering == DeviceState::kConfiguring ||
              recovering == DeviceState::kRecovering)
      << device::to_string(recovering);

  // Back again: frames resume by themselves, with the sequence and the clock going on.
  ASSERT_TRUE(fake.start());
  const auto restarted = std::chrono::steady_clock::now();
  std::vector<CapturedPair> after = capture(source, 3, 300, 200ms);
  ASSERT_EQ(after.size(), 3u) << source.status().last_error;
  std::cout << "frames again "
            << std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                     restarted)
                   .count()
            << " ms after the restart: " << device::format_device_status(source.status(), monotonic_now_ns())
            << '\n';
  expect_well_formed(after);
  EXPECT_GT(after.front().t, pairs.back().t);
  EXPECT_GT(after.front().sequence, pairs.back().sequence);
  st = source.status();
  EXPECT_EQ(st.state, DeviceState::kStreaming);
  EXPECT_GE(st.counter("reopens"), 1u);
  EXPECT_EQ(st.counter("frames"), pairs.size() + after.size());
  // The restarted camera came up with its default exposure; the source set ours again.
  EXPECT_DOUBLE_EQ(*source.exposure_us(), 5000.0);
  EXPECT_DOUBLE_EQ(*source.gain(), 3.0);
  source.stop();
  EXPECT_EQ(source.status().state, DeviceState::kClosed);
}

TEST_F(AravisFakeCameraTest, PairsTwoCamerasByTimestamp) {
  // Only one fake GigE camera fits on 127.0.0.1: the right one is Aravis's in-process fake.
  FakeGvCamera fake(binary_, serial("P"));
  ASSERT_TRUE(fake.start());
  AravisSource source(options_for({fake.device_id(), "Fake_1"}));
  ASSERT_TRUE(start_source(source));
  std::vector<CapturedPair> pairs = capture(source, 10, 40, 500ms);
  ASSERT_EQ(pairs.size(), 10u) << source.status().last_error;
  expect_well_formed(pairs);
  const device::DeviceStatus st = source.status();
  EXPECT_EQ(st.counter("frames"), 10u);
  EXPECT_EQ(st.details.rfind("pair: ", 0), 0u) << st.details;
  ASSERT_TRUE(source.set_exposure_us(4000.0).ok());
  EXPECT_DOUBLE_EQ(*source.exposure_us(), 4000.0);
}

TEST_F(AravisFakeCameraTest, IncompleteBuffersAreCountedAsDropsAndEndInAStall) {
  // 30 % of the packets lost: no frame of ~110 packets arrives whole (resends cannot keep up).
  FakeGvCamera fake(binary_, serial("L"), 300);
  ASSERT_TRUE(fake.start());
  AravisSource source(options_for({fake.device_id()}));
  ASSERT_TRUE(start_source(source));
  // Buffers arrive, none whole: stalled once the whole-frame grace (1 s) is over, before 10
  // calls of 200 ms; every buffer was counted.
  int calls = 0;
  while (source.status().state != DeviceState::kStalled && calls < 10) {
    Result<CapturedPair> p = source.next(200ms);
    EXPECT_FALSE(p.ok());
    ++calls;
  }
  const device::DeviceStatus st = source.status();
  EXPECT_EQ(st.state, DeviceState::kStalled) << "after " << calls << " calls";
  EXPECT_EQ(st.counter("frames"), 0u);
  EXPECT_GE(st.counter("incomplete"), 3u);
  // Frames lost; a frame torn apart can leave more than one incomplete buffer.
  EXPECT_GE(st.counter("drops"), 3u);
  EXPECT_NE(st.last_error.find("only incomplete buffers"), std::string::npos) << st.last_error;
  std::cout << device::format_device_status(st, monotonic_now_ns()) << '\n';
}

TEST_F(AravisFakeCameraTest, DropsAccountForEverySequenceGap) {
  // A lossy link (0.5 % of the packets lost): some frames arrive whole, some do not.
  FakeGvCamera fake(binary_, serial("D"), 5);
  ASSERT_TRUE(fake.start());
  AravisSource source(options_for({fake.device_id()}));
  ASSERT_TRUE(start_source(source));
  std::vector<CapturedPair> first = capture(source, 1, 20, 500ms);
  ASSERT_EQ(first.size(), 1u) << source.status().last_error;
  const std::uint64_t drops_before = source.status().counter("drops");
  std::vector<CapturedPair> pairs = capture(source, 20, 100, 500ms);
  ASSERT_EQ(pairs.size(), 20u) << source.status().last_error;
  const device::DeviceStatus st = source.status();
  ASSERT_EQ(st.counter("reopens"), 0u) << "a reopen restarts the sequence without a gap";
  // Every sequence number between the first and the last pair was either delivered or dropped.
  const std::uint64_t span = pairs.back().sequence - first.front().sequence;
  EXPECT_EQ(span, pairs.size() + (st.counter("drops") - drops_before));
  std::cout << "sequence " << first.front().sequence << ".." << pairs.back().sequence << ": "
            << device::format_device_status(st, monotonic_now_ns()) << '\n';
}

TEST(AravisSourceTest, MissingCameraIsAClearErrorAndNextKeepsRetrying) {
  const std::string id = "SOV-NO-SUCH-CAMERA-" + std::to_string(::getpid());
  AravisOptions options;
  options.device_ids = {id};
  AravisSource source(options);
  const Status started = source.start();
  ASSERT_FALSE(started.ok());
  EXPECT_EQ(started.error().code, ErrorCode::kNotFound);
  EXPECT_NE(started.error().message.find("no Aravis camera '" + id + "'"), std::string::npos)
      << started.error().message;
  device::DeviceStatus st = source.status();
  EXPECT_EQ(st.state, DeviceState::kRecovering);
  EXPECT_EQ(st.counter("open_failures"), 1u);
  EXPECT_EQ(st.last_error, started.error().message);
  // A live camera has no end: next() says timeout (not kNotFound) while it retries.
  Result<CapturedPair> p = source.next(20ms);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().code, ErrorCode::kTimeout);
  source.stop();
  EXPECT_EQ(source.status().state, DeviceState::kClosed);
}

TEST(AravisSourceTest, FactoryMakesTheAravisScheme) {
  Result<std::unique_ptr<CameraSource>> one = make_camera_source("aravis:CAM1", CameraSettings{});
  ASSERT_TRUE(one.ok()) << one.error().message;
  EXPECT_EQ((*one)->status().backend, "aravis:CAM1");
  EXPECT_EQ((*one)->status().state, DeviceState::kClosed);
  Result<std::unique_ptr<CameraSource>> pair = make_camera_source("aravis:L,R", CameraSettings{});
  ASSERT_TRUE(pair.ok());
  EXPECT_EQ((*pair)->status().backend, "aravis:L,R");
  Result<std::unique_ptr<CameraSource>> any = make_camera_source("aravis", CameraSettings{});
  ASSERT_TRUE(any.ok());
  EXPECT_EQ((*any)->status().backend, "aravis");
  Result<std::unique_ptr<CameraSource>> bad = make_camera_source("aravis:A,B,C", CameraSettings{});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace sov::camera
