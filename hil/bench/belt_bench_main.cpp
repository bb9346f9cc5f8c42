// sov-belt-bench: encode-and-send latency per belt frame on each host transport, against peers that
// drain as fast as they can (a pseudo-terminal for serial, an AF_UNIX CAN frame socket pair for
// classic CAN and CAN FD, the in-memory fake), or against a real belt named by a transport spec.
// Prints median / p95 / max microseconds and wire bytes per frame. A benchmark: it asserts nothing.

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <memory>
#include <random>
#include <thread>
#include <vector>

#include "sov/belt/protocol.hpp"
#include "sov/belt_link/can_transport.h"
#include "sov/belt_link/factory.h"
#include "sov/belt_link/fake_transport.h"
#include "sov/belt_link/serial_transport.h"
#include "sov/common/cli.h"
#include "sov/eval/percentile.h"

namespace {

using sov::belt_link::Clock;
using sov::belt_link::Transport;
using sov::belt_link::TransportConfig;

/// Reads and throws away everything on `fd` until stopped: the belt end of a built-in peer.
class Drain {
 public:
  explicit Drain(int fd) : fd_(fd), thread_([this] { run(); }) {}
  ~Drain() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  Drain(const Drain&) = delete;
  Drain& operator=(const Drain&) = delete;

 private:
  void run() {
    std::uint8_t buf[4096];
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) > 0) (void)!::read(fd_, buf, sizeof buf);
    }
  }
  int fd_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// A scene with `objects` objects, filled the way the daemon fills it (values in range).
sov::belt::SceneFrame scene(std::size_t objects, std::mt19937& rng) {
  sov::belt::SceneFrame s;
  s.mode = sov::belt::Mode::kWalk;
  s.object_count = static_cast<std::uint8_t>(objects);
  for (std::size_t i = 0; i < objects; ++i) {
    auto& o = s.objects[i];
    o.id = static_cast<std::uint16_t>(i);
    o.azimuth_cdeg = static_cast<std::int16_t>(std::uniform_int_distribution<int>(-18000, 18000)(rng));
    o.distance_mm = static_cast<std::uint16_t>(std::uniform_int_distribution<int>(300, 10000)(rng));
    o.urgency = 100;
  }
  return s;
}

struct Row {
  std::string name;
  std::vector<double> us;
  std::uint64_t wire_bytes = 0, frames = 0, failures = 0;
};

Row run(const std::string& name, Transport& t, int frames, std::size_t objects) {
  Row row{name, {}, 0, 0, 0};
  for (int i = 0; i < 50 && t.state() != sov::belt_link::LinkState::kUp; ++i) {
    t.service(Clock::now());
    if (t.state() != sov::belt_link::LinkState::kUp)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (t.state() != sov::belt_link::LinkState::kUp) {
    std::cerr << "sov-belt-bench: " << name << " did not come up: " << t.status_details() << "\n";
    return row;
  }
  std::mt19937 rng(1);
  std::vector<std::uint8_t> buf(sov::belt::kMaxFrameSize);
  const std::uint64_t bytes0 = t.counters().bytes_sent;
  for (int i = 0; i < frames; ++i) {
    const auto s = scene(objects, rng);  // built outside the timed span, as the daemon's scene model is
    const auto t0 = Clock::now();
    const auto n = sov::belt::encode(static_cast<std::uint16_t>(i), s, buf);
    const bool ok = n.ok() && t.send({buf.data(), n.value}, t0).ok();
    const auto t1 = Clock::now();
    if (!ok) {
      ++row.failures;
      continue;
    }
    row.us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    t.service(Clock::now());  // read what the belt sent, as the daemon's loop does
  }
  row.frames = row.us.size();
  row.wire_bytes = t.counters().bytes_sent - bytes0;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  sov::cli::Parser p(
      "sov-belt-bench", "[SPEC] [options]",
      "Encode-and-send latency per SceneFrame on the serial (pty), CAN and CAN FD (socket pair)\n"
      "and fake transports, or on the real belt a transport SPEC names.");
  p.set_positionals("SPEC (optional: serial:/dev/ttyACM0, can:can0[,fd], usb[:VID:PID])", 0, 1);
  p.add_option("--frames", "N", "frames per transport (default 2000)");
  p.add_option("--objects", "K", "objects per scene, 0..32 (default 32)");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  const auto frames = p.int_value("--frames", 1, 1'000'000);
  const auto objects = p.int_value("--objects", 0, 32);
  if (!frames || !objects) {
    std::cerr << (frames ? objects.error().message : frames.error().message) << "\n";
    return sov::cli::kUsageExit;
  }
  const int n = static_cast<int>(frames->value_or(2000));
  const auto k = static_cast<std::size_t>(objects->value_or(32));
  TransportConfig cfg;
  cfg.receive_timeout = std::chrono::milliseconds(0);
  cfg.send_timeout = std::chrono::milliseconds(20);

  std::vector<Row> rows;
  if (!p.positionals().empty()) {
    auto t = sov::belt_link::make_transport(p.positionals()[0], cfg);
    if (!t) {
      std::cerr << "sov-belt-bench: " << t.error().message << "\n";
      return sov::cli::kUsageExit;
    }
    rows.push_back(run((*t)->describe(), **t, n, k));
  } else {
    {
      sov::belt_link::FakeTransport fake(cfg);
      rows.push_back(run("fake (encode only)", fake, n, k));
    }
    {
      const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
      if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) {
        std::perror("sov-belt-bench: posix_openpt");
        return 1;
      }
      Drain drain(master);
      sov::belt_link::SerialTransport serial(::ptsname(master), 115200, cfg);
      rows.push_back(run("serial over pty", serial, n, k));
    }
    for (const bool fd : {false, true}) {
      int peer = -1;
      auto opener = [&peer, fd](const std::string&, std::uint32_t) -> sov::Result<sov::belt_link::CanSocket> {
        int sv[2];
        if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, sv) != 0) {
          return sov::make_error(sov::ErrorCode::kIo, "socketpair");
        }
        peer = sv[1];
        return sov::belt_link::CanSocket{sv[0], fd};
      };
      sov::belt_link::CanTransport can("pair", fd, cfg, opener);
      can.service(Clock::now());
      Drain drain(peer);
      rows.push_back(run(fd ? "CAN FD over socket pair" : "classic CAN over socket pair", can, n, k));
    }
  }

  const std::size_t frame_bytes = sov::belt::scene_frame_size(k);
  std::printf("SceneFrame with %zu objects: %zu bytes, %d frames a transport\n", k, frame_bytes, n);
  std::printf("%-30s %10s %10s %10s %10s %8s\n", "transport", "wire B", "median us", "p95 us", "max us",
              "failed");
  for (const Row& r : rows) {
    const double wire =
        r.frames > 0 ? static_cast<double>(r.wire_bytes) / static_cast<double>(r.frames) : 0.0;
    std::printf("%-30s %10.1f %10.1f %10.1f %10.1f %8llu\n", r.name.c_str(), wire,
                sov::eval::percentile(r.us, 50), sov::eval::percentile(r.us, 95),
                sov::eval::percentile(r.us, 100), static_cast<unsigned long long>(r.failures));
  }
  return 0;
}
