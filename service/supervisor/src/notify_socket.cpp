#include "notify_socket.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace sov::supervisor {

NotifySocket::NotifySocket() {
  const char* env = std::getenv("NOTIFY_SOCKET");
  if (env == nullptr) return;
  const std::string_view address = env;
  // As sd_notify: an absolute path, or '@' for the abstract namespace; anything else is not ours.
  if (address.size() < 2 || (address[0] != '/' && address[0] != '@')) return;
  if (address.size() >= sizeof addr_.sun_path) return;
  addr_.sun_family = AF_UNIX;
  std::memcpy(addr_.sun_path, address.data(), address.size());
  if (address[0] == '@') addr_.sun_path[0] = '\0';  // abstract: the length ends the name, no NUL
  addr_len_ =
      static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address.size() + (address[0] == '@' ? 0 : 1));
  fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
}

NotifySocket::~NotifySocket() {
  if (fd_ >= 0) ::close(fd_);
}

NotifySocket::Send NotifySocket::send(std::string_view text) {
  if (fd_ < 0) return Send::kNoSocket;
  for (;;) {
    const ssize_t n = ::sendto(fd_, text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL,
                               reinterpret_cast<const sockaddr*>(&addr_), addr_len_);
    if (n >= 0) return Send::kSent;
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) return Send::kBusy;
    last_error_ = std::strerror(errno);
    return Send::kFailed;
  }
}

}  // namespace sov::supervisor
