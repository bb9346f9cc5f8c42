#include "sov/supervisor/systemd_notifier.h"

#include <systemd/sd-daemon.h>

#include "notify_socket.h"

namespace sov::supervisor {

namespace {

bool is_status_only(const std::string& text) {
  return text.rfind("STATUS=", 0) == 0;
}

}  // namespace

SystemdNotifier::SystemdNotifier() : socket_(std::make_unique<NotifySocket>()) {
  std::uint64_t usec = 0;
  // 0 = not enabled (or WATCHDOG_PID names another process), > 0 = enabled, < 0 = malformed.
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0) interval_ = std::chrono::microseconds(usec / 2);
}

SystemdNotifier::~SystemdNotifier() = default;

void SystemdNotifier::queue(std::string text) {
  if (!socket_->usable()) return;
  // A newer STATUS= replaces one that has not gone out yet: systemd shows only the latest.
  if (is_status_only(text) && !waiting_.empty() && is_status_only(waiting_.back())) {
    waiting_.back() = std::move(text);
  } else {
    waiting_.push_back(std::move(text));
  }
  flush();
}

void SystemdNotifier::flush() {
  while (!waiting_.empty()) {
    switch (socket_->send(waiting_.front())) {
      case NotifySocket::Send::kSent: break;
      case NotifySocket::Send::kBusy: ++busy_; return;
      case NotifySocket::Send::kFailed:
        ++failures_;  // not deliverable (the socket is gone): waiting would not help
        break;
      case NotifySocket::Send::kNoSocket: waiting_.clear(); return;
    }
    waiting_.erase(waiting_.begin());
  }
}

void SystemdNotifier::ready(const std::string& status) {
  last_status_ = status;
  queue("READY=1\nSTATUS=" + status);
}

void SystemdNotifier::status(const std::string& status) {
  if (status == last_status_) {
    flush();
    return;
  }
  last_status_ = status;
  queue("STATUS=" + status);
}

void SystemdNotifier::stopping() {
  queue("STOPPING=1");
}

bool SystemdNotifier::ping_if_due(TimestampNs now_ns) {
  flush();
  if (!interval_) return false;
  const TimestampNs interval_ns = std::chrono::nanoseconds(*interval_).count();
  if (last_ping_ns_ != 0 && now_ns - last_ping_ns_ < interval_ns) return false;
  if (!waiting_.empty()) return false;  // in order: READY=1 before the first ping
  switch (socket_->send("WATCHDOG=1")) {
    case NotifySocket::Send::kSent: break;
    case NotifySocket::Send::kBusy: ++busy_; return false;
    case NotifySocket::Send::kFailed: ++failures_; return false;
    case NotifySocket::Send::kNoSocket: return false;
  }
  last_ping_ns_ = now_ns;
  ++pings_;
  return true;
}

}  // namespace sov::supervisor
