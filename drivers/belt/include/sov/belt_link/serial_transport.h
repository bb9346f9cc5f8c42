#pragma once
// \brief The belt over a serial port (USB CDC-ACM /dev/ttyACM*, or a UART): termios raw mode,
// exclusive open, every frame COBS-encoded with a 0x00 delimiter (docs/belt-protocol.md 5.1).
// A port that vanishes (EIO, ENXIO, hang-up: the cable was pulled) drops the link; the state machine
// reopens the same path after the backoff, so a udev symlink that reappears is picked up again.

#include <array>
#include <cstdint>
#include <string>

#include "sov/belt/cobs.hpp"
#include "sov/belt_link/link_transport.h"

namespace sov::belt_link {

class SerialTransport final : public LinkTransport {
 public:
  /// \brief Baud rates termios can set (standard rates 1200 .. 4000000).
  static bool supports_baud(std::uint32_t baud);

  SerialTransport(std::string path, std::uint32_t baud, const TransportConfig& config);
  ~SerialTransport() override;
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;

  /// "serial:/dev/ttyACM0@115200".
  [[nodiscard]] std::string describe() const override;

 protected:
  Status open_link() override;
  void close_link() override;
  IoStatus poll_link(Clock::time_point deadline) override;
  IoStatus write_frame(std::span<const std::uint8_t> frame, Clock::time_point deadline) override;

 private:
  /// Feeds received bytes to the deframer one delimited block at a time, so the bytes of every
  /// block that fails can be counted.
  void consume(std::span<const std::uint8_t> data);
  IoStatus write_all(std::span<const std::uint8_t> bytes, Clock::time_point deadline);

  std::string path_;
  std::uint32_t baud_;
  int fd_ = -1;
  belt::SerialDeframer deframer_;
  std::size_t block_len_ = 0;  // bytes of the block being collected (no delimiter seen yet)
  bool resync_ = true;         // prefix the next frame with 0x00 (after open, after a partial write)
  std::array<std::uint8_t, belt::kMaxSerialFrameSize + 1> tx_{};
};

}  // namespace sov::belt_link
