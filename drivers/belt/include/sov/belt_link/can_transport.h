#pragma once
// \brief The belt over SocketCAN (CAN_RAW): classic 8-byte frames, or CAN FD 64-byte frames when
// asked for and the interface's MTU is CANFD_MTU; the protocol's own segmentation (PCI byte, one
// reassembly context per id, docs/belt-protocol.md 5.4); error frames counted, bus-off drops the link
// and the state machine reopens the socket after the backoff (the controller itself restarts through
// the interface's restart-ms, which needs CAP_NET_ADMIN to set and is the integrator's to configure).
//
// The socket sits behind a seam (CanSocketOpener) so tests drive the transport with a peer that
// exchanges struct can_frame / canfd_frame over socketpair(AF_UNIX, SOCK_SEQPACKET): each read() then
// returns one frame of CAN_MTU or CANFD_MTU bytes exactly as CAN_RAW does.

#include <cstdint>
#include <functional>
#include <string>

#include "sov/belt/can.hpp"
#include "sov/belt_link/link_transport.h"

namespace sov::belt_link {

/// An open, non-blocking CAN_RAW socket (or a test's stand-in) the transport then owns.
struct CanSocket {
  int fd = -1;
  bool fd_frames = false;  // the socket carries CAN FD frames (the interface's MTU is CANFD_MTU)
};

/// Identifiers on the bus (11-bit; docs/belt-protocol.md 5.4 defaults).
struct CanIds {
  std::uint32_t host_control = belt::kCanIdHostControl;  // Heartbeat, Config
  std::uint32_t host_scene = belt::kCanIdHostScene;      // SceneFrame
  std::uint32_t belt = belt::kCanIdBelt;                 // BeltStatus, Ack: the only id received
};

/// Opens a socket for an interface name, receiving only `rx_id` and error frames.
using CanSocketOpener = std::function<Result<CanSocket>(const std::string& ifname, std::uint32_t rx_id)>;

/// \brief The real opener: socket(PF_CAN, SOCK_RAW, CAN_RAW), CAN_RAW_FD_FRAMES when the interface's
/// MTU is CANFD_MTU, CAN_RAW_FILTER on rx_id, CAN_RAW_ERR_FILTER for bus-off, controller problems,
/// restarts and TX timeouts. kUnsupported when the kernel has no AF_CAN, kNotFound for an unknown
/// interface, kIo when it is down.
Result<CanSocket> open_can_raw(const std::string& ifname, std::uint32_t rx_id);

/// Bus-level counters beyond TransportCounters, for the technician console.
struct CanBusCounters {
  std::uint64_t error_frames = 0;         // every error frame read
  std::uint64_t bus_off = 0;              // CAN_ERR_BUSOFF (each one drops the link)
  std::uint64_t controller_problems = 0;  // CAN_ERR_CRTL: warning / passive / overflow
  std::uint64_t restarts = 0;             // CAN_ERR_RESTARTED
  std::uint64_t tx_timeouts = 0;          // CAN_ERR_TX_TIMEOUT
  std::uint64_t foreign_frames = 0;       // other ids, extended ids, RTR: skipped
  std::uint8_t tx_error_count = 0;        // the controller's TEC / REC from the last error frame
  std::uint8_t rx_error_count = 0;
};

class CanTransport final : public LinkTransport {
 public:
  /// A full 32-object scene is 77 classic CAN frames, up to 10 400 bits with worst-case stuffing:
  /// 20.8 ms at 500 kbit/s (docs/belt-protocol.md section 8). A shorter send deadline would time out
  /// every full scene on a healthy bus, so classic CAN never uses less than this (1.5x the bus time).
  static constexpr std::chrono::milliseconds kClassicCanMinSendTimeout{32};
  /// The config this transport runs with: `config` with the classic-CAN floor on send_timeout applied.
  static TransportConfig effective_config(TransportConfig config, bool use_fd);

  /// \param use_fd send CAN FD frames (the open fails with kUnsupported when the socket has none).
  CanTransport(std::string ifname, bool use_fd, const TransportConfig& config,
               CanSocketOpener opener = open_can_raw, CanIds ids = {});
  ~CanTransport() override;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;

  /// "can:can0" or "can:can0,fd".
  [[nodiscard]] std::string describe() const override;
  /// The bus counters and the last error, one line.
  [[nodiscard]] std::string status_details() const override;
  [[nodiscard]] const CanBusCounters& bus_counters() const { return bus_; }

 protected:
  Status open_link() override;
  void close_link() override;
  IoStatus poll_link(Clock::time_point deadline) override;
  IoStatus write_frame(std::span<const std::uint8_t> frame, Clock::time_point deadline) override;

 private:
  /// One frame read from the socket (n bytes: CAN_MTU or CANFD_MTU when well-formed).
  IoStatus handle(const std::uint8_t* raw, std::size_t n);
  IoStatus handle_error_frame(std::uint32_t can_id, std::span<const std::uint8_t> data);
  void handle_segment(std::span<const std::uint8_t> data);
  IoStatus write_raw(const void* raw, std::size_t n, Clock::time_point deadline);

  std::string ifname_;
  bool use_fd_;
  CanSocketOpener opener_;
  CanIds ids_;
  CanSocket sock_;
  belt::CanChannel rx_;
  CanBusCounters bus_;
};

}  // namespace sov::belt_link
