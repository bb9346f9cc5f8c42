#pragma once
// \brief The one place a belt backend is chosen: a transport spec string -> a Transport.
//   "serial:/dev/ttyACM0[@baud]"  USB CDC-ACM or UART (default 115200 baud)
//   "can:can0[,fd]"               SocketCAN; ",fd" sends CAN FD frames (the interface must have CANFD_MTU)
//   "usb:VID:PID" | "usb"         libusb vendor bulk interface, by id or by the first class-0xFF interface
//   "fake"                        FakeTransport (tests)

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "sov/belt_link/transport.h"

namespace sov::belt_link {

enum class TransportKind : std::uint8_t { kSerial, kCan, kUsb, kFake };

struct TransportSpec {
  TransportKind kind = TransportKind::kFake;
  std::string device;           // serial path or CAN interface name
  std::uint32_t baud = 115200;  // serial
  bool can_fd = false;          // can
  bool usb_by_id = false;       // usb: false = first vendor-class (0xFF) interface
  std::uint16_t usb_vid = 0, usb_pid = 0;
};

/// \brief Parses a spec; kInvalidInput with a message that quotes the spec when it is malformed.
Result<TransportSpec> parse_transport_spec(std::string_view spec);

/// \brief Builds the backend a spec names. Nothing is opened yet: the first service() opens it.
Result<std::unique_ptr<Transport>> make_transport(std::string_view spec, const TransportConfig& config = {});

}  // namespace sov::belt_link
