// The real SocketCAN opener (the CanTransport's seam towards the kernel).
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "sov/belt_link/can_transport.h"

namespace sov::belt_link {
namespace {

Error fail(int fd, ErrorCode code, const std::string& what) {
  const int err = errno;
  if (fd >= 0) (void)::close(fd);
  return make_error(code, what + ": " + std::strerror(err));
}

}  // namespace

Result<CanSocket> open_can_raw(const std::string& ifname, std::uint32_t rx_id) {
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    return fail(-1, errno == EAFNOSUPPORT ? ErrorCode::kUnsupported : ErrorCode::kIo, "socket(AF_CAN)");
  }
  ifreq ifr{};
  if (ifname.size() >= sizeof ifr.ifr_name) {
    (void)::close(fd);
    return make_error(ErrorCode::kInvalidInput, "CAN interface name too long: " + ifname);
  }
  std::memcpy(ifr.ifr_name, ifname.c_str(), ifname.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) return fail(fd, ErrorCode::kNotFound, "CAN interface " + ifname);
  const int ifindex = ifr.ifr_ifindex;
  if (::ioctl(fd, SIOCGIFFLAGS, &ifr) != 0) return fail(fd, ErrorCode::kIo, "SIOCGIFFLAGS " + ifname);
  if ((ifr.ifr_flags & IFF_UP) == 0) {
    (void)::close(fd);
    return make_error(ErrorCode::kIo, "CAN interface " + ifname + " is down");
  }
  CanSocket out{fd, false};
  if (::ioctl(fd, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu == CANFD_MTU) {
    const int on = 1;
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) != 0) {
      return fail(fd, ErrorCode::kIo, "CAN_RAW_FD_FRAMES " + ifname);
    }
    out.fd_frames = true;
  }
  // Only the belt's standard id, data frames (RTR and extended ids do not match the mask).
  const can_filter filter{rx_id & CAN_SFF_MASK, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, &filter, sizeof filter) != 0) {
    return fail(fd, ErrorCode::kIo, "CAN_RAW_FILTER " + ifname);
  }
  // Not CAN_ERR_BUSERROR: it can flood on a bad bus, and the controller's state changes carry the news.
  const can_err_mask_t errors = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) != 0) {
    return fail(fd, ErrorCode::kIo, "CAN_RAW_ERR_FILTER " + ifname);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    return fail(fd, ErrorCode::kIo, "bind CAN " + ifname);
  }
  return out;
}

}  // namespace sov::belt_link
