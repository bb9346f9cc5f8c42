#include "sov/belt_link/factory.h"

#include <charconv>

#include "sov/belt_link/can_transport.h"
#include "sov/belt_link/fake_transport.h"
#include "sov/belt_link/serial_transport.h"
#include "sov/belt_link/usb_transport.h"

namespace sov::belt_link {
namespace {

constexpr std::size_t kMaxIfNameLen = 15;  // IFNAMSIZ - 1

Error bad_spec(std::string_view spec, const char* why) {
  return make_error(ErrorCode::kInvalidInput,
                    "belt transport spec '" + std::string(spec) + "': " + why +
                        " (expected serial:/dev/ttyACM0[@baud], can:can0[,fd], usb[:VID:PID] or fake)");
}

bool parse_uint(std::string_view s, int base, std::uint64_t max, std::uint64_t& out) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return ec == std::errc{} && end == s.data() + s.size() && out <= max;
}

bool parse_hex16(std::string_view s, std::uint16_t& out) {
  std::uint64_t v = 0;
  if (s.size() != 4 || !parse_uint(s, 16, 0xFFFF, v)) return false;
  out = static_cast<std::uint16_t>(v);
  return true;
}

/// "usb:1d6b:0104" (lower-case hex) or "usb".
std::string canonical(const TransportSpec& s) {
  return s.usb_by_id ? "usb:" + usb_id_string(s.usb_vid, s.usb_pid) : std::string("usb");
}

}  // namespace

Result<TransportSpec> parse_transport_spec(std::string_view spec) {
  TransportSpec out;
  const std::size_t colon = spec.find(':');
  const std::string_view kind = spec.substr(0, colon);
  const bool has_arg = colon != std::string_view::npos;
  const std::string_view arg = has_arg ? spec.substr(colon + 1) : std::string_view{};

  if (kind == "fake") {
    if (has_arg) return bad_spec(spec, "fake takes no argument");
    out.kind = TransportKind::kFake;
    return out;
  }
  if (kind == "serial") {
    out.kind = TransportKind::kSerial;
    const std::size_t at = arg.rfind('@');
    out.device = std::string(arg.substr(0, at));
    if (out.device.empty() || out.device[0] != '/')
      return bad_spec(spec, "serial needs an absolute device path");
    if (at != std::string_view::npos) {
      std::uint64_t baud = 0;
      if (!parse_uint(arg.substr(at + 1), 10, 4000000, baud) || baud == 0)
        return bad_spec(spec, "bad baud rate");
      out.baud = static_cast<std::uint32_t>(baud);
    }
    return out;
  }
  if (kind == "can") {
    out.kind = TransportKind::kCan;
    const std::size_t comma = arg.find(',');
    out.device = std::string(arg.substr(0, comma));
    if (out.device.empty() || out.device.size() > kMaxIfNameLen ||
        out.device.find_first_of("/ ") != std::string::npos) {
      return bad_spec(spec, "can needs an interface name of 1 to 15 characters");
    }
    if (comma != std::string_view::npos) {
      if (arg.substr(comma + 1) != "fd") return bad_spec(spec, "the only can option is ',fd'");
      out.can_fd = true;
    }
    return out;
  }
  if (kind == "usb") {
    out.kind = TransportKind::kUsb;
    if (!has_arg) return out;
    const std::size_t sep = arg.find(':');
    if (sep == std::string_view::npos || !parse_hex16(arg.substr(0, sep), out.usb_vid) ||
        !parse_hex16(arg.substr(sep + 1), out.usb_pid)) {
      return bad_spec(spec, "usb ids are two 4-digit hex numbers VID:PID");
    }
    out.usb_by_id = true;
    return out;
  }
  return bad_spec(spec, "unknown transport kind");
}

Result<std::unique_ptr<Transport>> make_transport(std::string_view spec, const TransportConfig& config) {
  auto parsed = parse_transport_spec(spec);
  if (!parsed.ok()) return parsed.error();
  switch (parsed->kind) {
    case TransportKind::kFake: return std::unique_ptr<Transport>(std::make_unique<FakeTransport>(config));
    case TransportKind::kSerial:
      if (!SerialTransport::supports_baud(parsed->baud)) {
        return make_error(ErrorCode::kInvalidInput,
                          "belt transport spec '" + std::string(spec) + "': baud rate termios cannot set");
      }
      return std::unique_ptr<Transport>(
          std::make_unique<SerialTransport>(parsed->device, parsed->baud, config));
    case TransportKind::kCan:
      return std::unique_ptr<Transport>(
          std::make_unique<CanTransport>(parsed->device, parsed->can_fd, config));
    case TransportKind::kUsb: {
      const UsbMatch match{parsed->usb_by_id, parsed->usb_vid, parsed->usb_pid};
      return std::unique_ptr<Transport>(
          std::make_unique<UsbTransport>(make_libusb_device(match), canonical(*parsed), config));
    }
  }
  return make_error(ErrorCode::kInternal, "belt transport '" + std::string(spec) + "': unhandled kind");
}

}  // namespace sov::belt_link
