// SocketCAN (CAN_RAW) port: receives the host's segments on kCanIdHostControl / kCanIdHostScene and
// sends the belt's frames on kCanIdBelt, segmented per docs/belt-protocol.md 5.4.
#include <cerrno>
#include <cstring>

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "sov/belt/can.hpp"
#include "sov/belt_sim/port.h"

namespace sov::belt_sim {

namespace {

class CanPort final : public Port {
 public:
  CanPort(std::string iface, int fd, bool can_fd) : iface_(std::move(iface)), fd_(fd), can_fd_(can_fd) {}
  ~CanPort() override { ::close(fd_); }
  CanPort(const CanPort&) = delete;
  CanPort& operator=(const CanPort&) = delete;

  [[nodiscard]] std::string describe() const override { return "can " + iface_ + (can_fd_ ? " fd" : ""); }
  [[nodiscard]] int poll_fd() const override { return fd_; }

  Status read_into(belt::fw::Firmware& fw, std::uint32_t now_ms) override {
    for (;;) {
      canfd_frame f{};
      const ssize_t n = ::read(fd_, &f, sizeof(f));
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN || errno == EWOULDBLOCK) return {};
        return make_error(ErrorCode::kIo, "can " + iface_ + ": read: " + std::strerror(errno));
      }
      if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) continue;
      if (f.can_id & (CAN_ERR_FLAG | CAN_RTR_FLAG | CAN_EFF_FLAG)) continue;  // error/remote/29-bit: not ours
      const std::size_t len = f.len <= CANFD_MAX_DLEN ? f.len : CANFD_MAX_DLEN;
      fw.feed_can(f.can_id & CAN_SFF_MASK, std::span<const std::uint8_t>(f.data, len), now_ms);
    }
  }

  void send(std::span<const std::uint8_t> frame) override {
    belt::CanSegmenter seg(frame, can_fd_ ? belt::kCanFdMtu : belt::kCanClassicMtu);
    while (!seg.done()) {
      canfd_frame f{};
      f.can_id = belt::kCanIdBelt;
      const belt::Result<std::size_t> r = seg.next(std::span<std::uint8_t>(f.data, sizeof(f.data)));
      if (!r.ok() || r.value == 0) return;
      f.len = static_cast<std::uint8_t>(r.value);
      if (can_fd_) f.flags = CANFD_BRS;
      const std::size_t size = can_fd_ ? CANFD_MTU : CAN_MTU;
      if (::write(fd_, &f, size) != static_cast<ssize_t>(size)) {
        ++tx_dropped_;  // TX queue full or bus-off: this frame is lost, the host's CRC check drops the rest
        return;
      }
    }
  }

 private:
  std::string iface_;
  int fd_;
  bool can_fd_;
};

Error socket_error(const std::string& iface, const std::string& what) {
  const int e = errno;
  std::string msg = "can " + iface + ": " + what + ": " + std::strerror(e);
  if (e == EAFNOSUPPORT) msg += " (this kernel has no SocketCAN: AF_CAN is not available)";
  return make_error(e == EAFNOSUPPORT ? ErrorCode::kUnsupported : ErrorCode::kIo, msg);
}

}  // namespace

Result<std::unique_ptr<Port>> open_can(const std::string& iface, bool fd) {
  const int s = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (s < 0) return socket_error(iface, "socket(AF_CAN, CAN_RAW)");
  auto fail = [&](const std::string& what) {
    Error e = socket_error(iface, what);
    ::close(s);
    return e;
  };
  if (iface.size() >= IFNAMSIZ) {
    ::close(s);
    return make_error(ErrorCode::kInvalidInput, "can " + iface + ": interface name too long");
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, iface.c_str(), iface.size() + 1);
  if (::ioctl(s, SIOCGIFINDEX, &ifr) < 0) return fail("SIOCGIFINDEX");
  const can_filter filters[2] = {{belt::kCanIdHostControl, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG},
                                 {belt::kCanIdHostScene, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG}};
  if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FILTER, filters, sizeof(filters)) < 0)
    return fail("CAN_RAW_FILTER");
  if (fd) {
    const int on = 1;
    if (::setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) < 0)
      return fail("CAN_RAW_FD_FRAMES");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(s, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) return fail("bind");
  return std::unique_ptr<Port>(new CanPort(iface, s, fd));
}

}  // namespace sov::belt_sim
