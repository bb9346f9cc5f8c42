#pragma once
// \brief The daemon's side of systemd's notify protocol (sd_notify(3)): READY=1 once, WATCHDOG=1 at
// half of WATCHDOG_USEC (sd_watchdog_enabled(3), libsystemd), STATUS= lines, STOPPING=1. Without a
// NOTIFY_SOCKET (started by hand, in a test that does not listen) every call is a no-op.
//
// No call blocks: the messages go out without waiting (src/notify_socket.h says why libsystemd's
// sd_notify() is not used for sending). When systemd's queue is full, READY=1, STOPPING=1 and the
// latest STATUS= wait, in order, and go out at the next call; a WATCHDOG=1 that cannot go out is
// not a ping: the next ping_if_due() tries again (so a systemd that reads nothing sees no pings, as
// it should).

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sov/common/time.h"

namespace sov::supervisor {

class NotifySocket;

class SystemdNotifier {
 public:
  /// Reads NOTIFY_SOCKET and WATCHDOG_USEC / WATCHDOG_PID (sd_watchdog_enabled) once.
  SystemdNotifier();
  ~SystemdNotifier();
  SystemdNotifier(const SystemdNotifier&) = delete;
  SystemdNotifier& operator=(const SystemdNotifier&) = delete;

  void ready(const std::string& status);
  void status(const std::string& status);
  void stopping();
  /// Sends WATCHDOG=1 if the ping interval has passed since the last one; true when it went out.
  bool ping_if_due(TimestampNs now_ns);
  /// Sends what waits; every other call does this first.
  void flush();

  /// Half of WATCHDOG_USEC; nullopt when systemd does not supervise us.
  std::optional<std::chrono::microseconds> ping_interval() const { return interval_; }
  std::uint64_t pings() const { return pings_; }
  /// Sends that found systemd's queue full (the message waited or the ping was retried).
  std::uint64_t busy() const { return busy_; }
  /// Messages dropped on an error other than a full queue.
  std::uint64_t failures() const { return failures_; }
  /// Messages waiting to go out.
  std::size_t waiting() const { return waiting_.size(); }

 private:
  void queue(std::string text);

  std::unique_ptr<NotifySocket> socket_;
  std::optional<std::chrono::microseconds> interval_;
  TimestampNs last_ping_ns_ = 0;
  std::uint64_t pings_ = 0;
  std::uint64_t busy_ = 0;
  std::uint64_t failures_ = 0;
  std::string last_status_;
  std::vector<std::string> waiting_;  // oldest first; at most READY, one STATUS, STOPPING
};

}  // namespace sov::supervisor
