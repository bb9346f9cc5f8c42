#pragma once
// Deadline-bounded waits on a non-blocking file descriptor, shared by the serial and CAN backends.

#include <poll.h>

#include "sov/belt_link/link_transport.h"

namespace sov::belt_link::detail {

/// Milliseconds left until `deadline`, rounded up, never negative (a poll() timeout).
int ms_until(Clock::time_point deadline);

/// What a poll() for `events` on fd found before `deadline`. kHangup: the device or peer hung up
/// (POLLHUP/POLLERR), whatever else is set; a reader may still drain buffered input, then drops the link.
enum class Ready : std::uint8_t { kReady, kTimeout, kHangup, kError };
Ready wait_fd(int fd, short events, Clock::time_point deadline);

/// An errno from read()/write() that means the device or peer is gone for good.
bool errno_means_gone(int err);

}  // namespace sov::belt_link::detail
