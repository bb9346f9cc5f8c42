#pragma once
// \brief The datagram socket of systemd's notify protocol (sd_notify(3): "$NOTIFY_SOCKET", a
// filesystem path or an abstract name starting with '@'), sending without ever blocking.
//
// libsystemd's sd_notify() sends on a blocking socket: when the receiver's queue is full (PID 1 busy,
// or any listener that reads late) the caller waits until it is read, for as long as that takes
// (net.unix.max_dgram_qlen is 10 by default: the eleventh unread message blocks). The daemon sends
// from its supervisor loop, which must go on watching the threads whatever systemd does, so the
// messages go out with MSG_DONTWAIT here and a full queue is reported as busy.

#include <sys/socket.h>
#include <sys/un.h>

#include <string>
#include <string_view>

namespace sov::supervisor {

class NotifySocket {
 public:
  enum class Send { kSent, kBusy, kFailed, kNoSocket };

  /// From NOTIFY_SOCKET as it is now; without it (or with an address this cannot use) every send
  /// is kNoSocket.
  NotifySocket();
  ~NotifySocket();
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  bool usable() const { return fd_ >= 0; }
  /// One datagram; kBusy when the receiver's queue is full (try again later), kFailed on any other
  /// error (`last_error()` says which).
  Send send(std::string_view text);
  const std::string& last_error() const { return last_error_; }

 private:
  int fd_ = -1;
  sockaddr_un addr_{};  // the NOTIFY_SOCKET address, built once
  socklen_t addr_len_ = 0;
  std::string last_error_;
};

}  // namespace sov::supervisor
