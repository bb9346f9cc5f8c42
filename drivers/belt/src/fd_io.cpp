#include "fd_io.h"

#include <cerrno>

namespace sov::belt_link::detail {

int ms_until(Clock::time_point deadline) {
  const auto left = deadline - Clock::now();
  if (left <= Clock::duration::zero()) return 0;
  return static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
}

Ready wait_fd(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, ms_until(deadline));
    if (r < 0) {
      if (errno == EINTR) continue;
      return Ready::kError;
    }
    if (r == 0) return Ready::kTimeout;
    if ((p.revents & (POLLHUP | POLLERR)) != 0) return Ready::kHangup;
    if ((p.revents & events) != 0) return Ready::kReady;
    return Ready::kError;  // POLLNVAL
  }
}

bool errno_means_gone(int err) {
  return err == EIO || err == ENXIO || err == ENODEV || err == EPIPE || err == EBADF || err == ENETDOWN;
}

}  // namespace sov::belt_link::detail
