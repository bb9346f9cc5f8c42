// Minimal bare-metal image that exercises every public entry point, so the link proves the library
// needs no heap, no exceptions and no OS. Not meant to run; it only has to link.
#include "sov/belt/can.hpp"
#include "sov/belt/cobs.hpp"
#include "sov/belt/protocol.hpp"
#include "sov/belt/stream_parser.hpp"
#include "sov/belt/usb.hpp"
#include "sov/belt_fw/firmware.hpp"

namespace {
sov::belt::StreamParser g_parser;
sov::belt::SerialDeframer g_serial;
sov::belt::CanReassembler<2> g_can;
sov::belt::UsbBulkAssembler g_usb(sov::belt::kUsbFullSpeedMps);
sov::belt::Message g_msg;
std::uint8_t g_tx[sov::belt::kMaxSerialFrameSize];
volatile std::uint8_t g_rx[64];
volatile std::uint32_t g_sink;
volatile std::uint32_t g_now_ms;
sov::belt::fw::Firmware g_fw(sov::belt::fw::ActuatorLayout{});
}  // namespace

int main() {
  using namespace sov::belt;
  std::uint8_t rx[64];
  for (std::size_t i = 0; i < sizeof(rx); ++i) rx[i] = g_rx[i];
  std::span<const std::uint8_t> f;
  (void)g_parser.push(rx);
  while (g_parser.next(f) || g_parser.flush(f)) g_sink = decode(f, g_msg).value;
  (void)g_serial.push(rx, f);
  if (!f.empty() && decode(f, g_msg).ok()) g_sink = g_sink + 1;
  if (g_can.push(kCanIdHostScene, std::span<const std::uint8_t>(rx).first(8)) == CanChannel::Event::kFrame)
    g_sink = decode(g_can.frame(), g_msg).value;
  if (g_usb.push(rx) == UsbBulkAssembler::Event::kFrame) g_sink = decode(g_usb.frame(), g_msg).value;

  BeltStatus st;
  const auto r = encode(1, st, g_tx);
  std::uint8_t wire[kMaxSerialFrameSize];
  g_sink = serial_encode(std::span<const std::uint8_t>(g_tx, r.value), wire).value;
  CanSegmenter seg(std::span<const std::uint8_t>(g_tx, r.value), kCanFdMtu);
  std::uint8_t can[kCanFdMtu];
  while (!seg.done()) g_sink = seg.next(can).value;
  UsbPacketizer usb(std::span<const std::uint8_t>(g_tx, r.value), kUsbFullSpeedMps);
  while (usb.next(f)) g_sink = f.size();

  // The firmware core: every input path, rendering and the motor drive, the output queue.
  g_fw.feed_serial(rx, g_now_ms);
  g_fw.feed_can(kCanIdHostScene, std::span<const std::uint8_t>(rx).first(8), g_now_ms);
  g_fw.feed_frame(rx, g_now_ms);
  const sov::belt::fw::ActuatorFrame& a = g_fw.render(g_now_ms);
  for (std::uint8_t i = 0; i < a.count; ++i)
    g_sink = sov::belt::fw::drive_level(a.motor[i], i, a.count, g_now_ms);
  while (g_fw.pop_output(f)) g_sink = f.size();
  return 0;
}
