#include "sov/belt_link/can_transport.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>

#include "fd_io.h"

namespace sov::belt_link {
namespace {

/// A data length CAN FD can carry (0..8, 12, 16, 20, 24, 32, 48, 64).
bool valid_fd_len(std::size_t len) {
  return len <= belt::kCanFdMtu && belt::can_dlc_to_len(belt::can_len_to_dlc(len)) == len;
}

/// A busy bus (or a babbling node on the belt's id) must not keep service() reading forever: 512
/// frames is about 70 ms of a fully loaded 500 kbit/s bus.
constexpr std::size_t kMaxFramesPerService = 512;

std::uint32_t sum_errors(const belt::CanStats& s) {
  return s.sequence_errors + s.aborted + s.frame_errors;
}

}  // namespace

TransportConfig CanTransport::effective_config(TransportConfig config, bool use_fd) {
  if (!use_fd && config.send_timeout < kClassicCanMinSendTimeout) {
    config.send_timeout = kClassicCanMinSendTimeout;
  }
  return config;
}

CanTransport::CanTransport(std::string ifname, bool use_fd, const TransportConfig& config,
                           CanSocketOpener opener, CanIds ids)
    : LinkTransport(effective_config(config, use_fd)),
      ifname_(std::move(ifname)),
      use_fd_(use_fd),
      opener_(std::move(opener)),
      ids_(ids) {}

CanTransport::~CanTransport() {
  close_link();
}

std::string CanTransport::describe() const {
  return "can:" + ifname_ + (use_fd_ ? ",fd" : "");
}

std::string CanTransport::status_details() const {
  std::string out =
      "can error_frames=" + std::to_string(bus_.error_frames) + " bus_off=" + std::to_string(bus_.bus_off) +
      " controller_problems=" + std::to_string(bus_.controller_problems) +
      " restarts=" + std::to_string(bus_.restarts) + " tx_timeouts=" + std::to_string(bus_.tx_timeouts) +
      " foreign_frames=" + std::to_string(bus_.foreign_frames) +
      " tec=" + std::to_string(bus_.tx_error_count) + " rec=" + std::to_string(bus_.rx_error_count);
  const std::string base = LinkTransport::status_details();
  return base.empty() ? out : out + "\n" + base;
}

Status CanTransport::open_link() {
  auto sock = opener_(ifname_, ids_.belt);
  if (!sock.ok()) return sock.error();
  sock_ = *sock;
  if (use_fd_ && !sock_.fd_frames) {
    return make_error(ErrorCode::kUnsupported,
                      "CAN interface " + ifname_ + " has no CAN FD (MTU is not CANFD_MTU)");
  }
  rx_.reset();
  return {};
}

void CanTransport::close_link() {
  if (sock_.fd >= 0) (void)::close(sock_.fd);
  sock_ = {};
}

IoStatus CanTransport::poll_link(Clock::time_point deadline) {
  switch (detail::wait_fd(sock_.fd, POLLIN, deadline)) {
    case detail::Ready::kReady: break;
    case detail::Ready::kTimeout: return IoStatus::kOk;
    case detail::Ready::kHangup: return IoStatus::kGone;
    case detail::Ready::kError: return IoStatus::kError;
  }
  alignas(canfd_frame) std::uint8_t raw[sizeof(canfd_frame) + 1];  // +1: an oversized read shows as such
  for (std::size_t frames = 0; frames < kMaxFramesPerService; ++frames) {
    const ssize_t n = ::read(sock_.fd, raw, sizeof raw);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return IoStatus::kOk;
      return detail::errno_means_gone(errno) ? IoStatus::kGone : IoStatus::kError;
    }
    if (n == 0) return IoStatus::kGone;  // the peer closed (socket pair); CAN_RAW never reads 0
    const IoStatus st = handle(raw, static_cast<std::size_t>(n));
    if (st != IoStatus::kOk) return st;
  }
  return IoStatus::kOk;  // the rest waits for the next service()
}

IoStatus CanTransport::handle(const std::uint8_t* raw, std::size_t n) {
  TransportCounters& c = mutable_counters();
  c.bytes_received += n;
  if (n != CAN_MTU && !(n == CANFD_MTU && sock_.fd_frames)) {
    ++c.rx_bad_frames;  // truncated or not a CAN frame at all
    c.rx_discarded_bytes += n;
    return IoStatus::kOk;
  }
  canfd_frame f{};
  std::memcpy(&f, raw, n);  // can_frame and canfd_frame share the id / length / data layout
  const std::size_t len = f.len;
  if ((f.can_id & CAN_ERR_FLAG) != 0) {
    return handle_error_frame(f.can_id, {f.data, std::min<std::size_t>(len, CAN_MAX_DLEN)});
  }
  const bool extended = (f.can_id & CAN_EFF_FLAG) != 0;
  const bool remote = (f.can_id & CAN_RTR_FLAG) != 0;
  if (extended || remote || (f.can_id & CAN_SFF_MASK) != ids_.belt) {
    ++bus_.foreign_frames;
    c.rx_discarded_bytes += n;
    return IoStatus::kOk;
  }
  const bool len_ok = n == CAN_MTU ? (len >= 1 && len <= CAN_MAX_DLEN) : (len >= 1 && valid_fd_len(len));
  if (!len_ok) {
    ++c.rx_bad_frames;  // DLC 0 or a length the frame kind cannot have
    c.rx_discarded_bytes += n;
    return IoStatus::kOk;
  }
  handle_segment({f.data, len});
  return IoStatus::kOk;
}

IoStatus CanTransport::handle_error_frame(std::uint32_t can_id, std::span<const std::uint8_t> data) {
  ++bus_.error_frames;
  if (data.size() >= 8) {
    bus_.tx_error_count = data[6];
    bus_.rx_error_count = data[7];
  }
  if ((can_id & CAN_ERR_CRTL) != 0) ++bus_.controller_problems;
  if ((can_id & CAN_ERR_RESTARTED) != 0) ++bus_.restarts;
  if ((can_id & CAN_ERR_TX_TIMEOUT) != 0) ++bus_.tx_timeouts;
  if ((can_id & CAN_ERR_BUSOFF) != 0) {
    ++bus_.bus_off;
    return IoStatus::kGone;  // the controller left the bus: drop, back off, reopen
  }
  return IoStatus::kOk;
}

void CanTransport::handle_segment(std::span<const std::uint8_t> data) {
  TransportCounters& c = mutable_counters();
  const belt::CanStats before = rx_.stats();
  const belt::CanChannel::Event ev = rx_.push(data);
  const belt::CanStats& after = rx_.stats();
  if (ev == belt::CanChannel::Event::kFrame) deliver(rx_.frame());
  c.rx_bad_frames += sum_errors(after) - sum_errors(before);
  if (after.orphans != before.orphans || after.duplicates != before.duplicates)
    c.rx_discarded_bytes += data.size();
}

IoStatus CanTransport::write_frame(std::span<const std::uint8_t> frame, Clock::time_point deadline) {
  const bool scene = frame[3] == static_cast<std::uint8_t>(belt::MsgType::kScene);
  const std::uint32_t id = scene ? ids_.host_scene : ids_.host_control;
  belt::CanSegmenter seg(frame, use_fd_ ? belt::kCanFdMtu : belt::kCanClassicMtu);
  while (!seg.done()) {
    canfd_frame f{};
    f.can_id = id;
    const auto len = seg.next({f.data, use_fd_ ? belt::kCanFdMtu : belt::kCanClassicMtu});
    if (!len.ok()) return IoStatus::kError;
    f.len = static_cast<std::uint8_t>(len.value);
    if (use_fd_) f.flags = CANFD_BRS;  // data phase at the faster bit rate
    const IoStatus st = write_raw(&f, use_fd_ ? CANFD_MTU : CAN_MTU, deadline);
    if (st != IoStatus::kOk) return st;  // the belt drops the partial frame at our next SOT
    mutable_counters().bytes_sent += len.value;
  }
  return IoStatus::kOk;
}

IoStatus CanTransport::write_raw(const void* raw, std::size_t n, Clock::time_point deadline) {
  for (;;) {
    const ssize_t w = ::send(sock_.fd, raw, n, MSG_NOSIGNAL);  // no SIGPIPE from a closed peer
    if (w == static_cast<ssize_t>(n)) return IoStatus::kOk;
    if (w >= 0) return IoStatus::kError;  // CAN_RAW writes a frame whole or not at all
    if (errno == EINTR) continue;
    if (errno == ENOBUFS) {
      // The interface's TX queue is full. CAN_RAW neither blocks on it nor clears POLLOUT, so poll()
      // would spin: retry every millisecond (a classic frame takes ~0.25 ms at 500 kbit/s).
      if (Clock::now() >= deadline) return IoStatus::kTimeout;
      std::this_thread::sleep_for(
          std::min<Clock::duration>(std::chrono::milliseconds(1), deadline - Clock::now()));
      continue;
    }
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      return detail::errno_means_gone(errno) ? IoStatus::kGone : IoStatus::kError;
    }
    switch (detail::wait_fd(sock_.fd, POLLOUT, deadline)) {
      case detail::Ready::kReady: break;
      case detail::Ready::kTimeout: return IoStatus::kTimeout;
      case detail::Ready::kHangup: return IoStatus::kGone;
      case detail::Ready::kError: return IoStatus::kError;
    }
  }
}

}  // namespace sov::belt_link
