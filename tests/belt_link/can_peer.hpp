// The belt's side of a CAN bus for the CAN transport's tests: the other end of a
// socketpair(AF_UNIX, SOCK_SEQPACKET) that exchanges struct can_frame / canfd_frame, one per message,
// as CAN_RAW does (this kernel has no AF_CAN, so no vcan).
#pragma once

#include <linux/can.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <vector>

#include "../belt_protocol/test_util.hpp"
#include "sov/belt/can.hpp"
#include "sov/belt_link/can_transport.h"

namespace sov::belt_link::test {

using belt::test::Bytes;

class CanPeer {
 public:
  ~CanPeer() { close(); }
  /// An opener for CanTransport: each call makes a new socket pair and keeps the peer end here.
  CanSocketOpener opener(bool fd_frames) {
    return [this, fd_frames](const std::string&, std::uint32_t) -> Result<CanSocket> {
      if (!available) return make_error(ErrorCode::kNotFound, "no such CAN interface");
      ++opens;
      close();
      int sv[2];
      if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK, 0, sv) != 0) {
        return make_error(ErrorCode::kIo, "socketpair");
      }
      fd_ = sv[1];
      return CanSocket{sv[0], fd_frames};
    };
  }
  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  void write_raw(const void* p, std::size_t n) const {
    if (::send(fd_, p, n, MSG_NOSIGNAL) != static_cast<ssize_t>(n)) ADD_FAILURE() << "peer write failed";
  }
  void write_classic(std::uint32_t id, const Bytes& data, std::uint8_t dlc_override = 0xFF) const {
    can_frame f{};
    f.can_id = id;
    f.len = dlc_override != 0xFF ? dlc_override : static_cast<std::uint8_t>(data.size());
    if (!data.empty()) std::memcpy(f.data, data.data(), std::min<std::size_t>(data.size(), CAN_MAX_DLEN));
    write_raw(&f, sizeof f);
  }
  void write_fd(std::uint32_t id, const Bytes& data, std::uint8_t len_override = 0xFF) const {
    canfd_frame f{};
    f.can_id = id;
    f.len = len_override != 0xFF ? len_override : static_cast<std::uint8_t>(data.size());
    if (!data.empty()) std::memcpy(f.data, data.data(), std::min<std::size_t>(data.size(), CANFD_MAX_DLEN));
    write_raw(&f, sizeof f);
  }
  /// The CAN data fields of one protocol frame, as the belt's segmenter makes them.
  static std::vector<Bytes> segments(const Bytes& frame, std::size_t mtu) {
    std::vector<Bytes> out;
    belt::CanSegmenter seg(frame, mtu);
    while (!seg.done()) {
      Bytes d(mtu);
      const auto n = seg.next(d);
      d.resize(n.value);
      out.push_back(d);
    }
    return out;
  }
  void send_frame(std::uint32_t id, const Bytes& frame, bool fd) const {
    for (const Bytes& s : segments(frame, fd ? belt::kCanFdMtu : belt::kCanClassicMtu)) {
      fd ? write_fd(id, s) : write_classic(id, s);
    }
  }

  struct Received {
    std::uint32_t id;
    Bytes data;
    std::size_t wire_size;  // CAN_MTU or CANFD_MTU
  };
  /// Every CAN frame the transport wrote and is waiting.
  [[nodiscard]] std::vector<Received> read_all() const {
    std::vector<Received> out;
    for (;;) {
      canfd_frame f{};
      const ssize_t n = ::recv(fd_, &f, sizeof f, MSG_DONTWAIT);
      if (n <= 0) return out;
      out.push_back({f.can_id, Bytes(f.data, f.data + f.len), static_cast<std::size_t>(n)});
    }
  }
  /// Reassembles what the transport wrote, as the belt would: the protocol frames, per id in order.
  [[nodiscard]] std::vector<std::pair<std::uint32_t, Bytes>> read_frames() const {
    std::vector<std::pair<std::uint32_t, Bytes>> out;
    belt::CanReassembler<2> r;
    for (const Received& f : read_all()) {
      if (r.push(f.id, f.data) == belt::CanChannel::Event::kFrame) {
        out.emplace_back(r.frame_id(), Bytes(r.frame().begin(), r.frame().end()));
      }
    }
    return out;
  }

  bool available = true;
  int opens = 0;

 private:
  int fd_ = -1;
};

}  // namespace sov::belt_link::test
