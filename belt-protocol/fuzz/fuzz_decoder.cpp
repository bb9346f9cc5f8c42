// libFuzzer target: arbitrary bytes through the decoder, the stream parser and every deframer.
// Invariants: nothing reads out of bounds (ASan), no UB (UBSan), every frame a deframer delivers passes
// check_frame(), and whatever decodes re-encodes to exactly the same bytes.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "sov/belt/can.hpp"
#include "sov/belt/cobs.hpp"
#include "sov/belt/protocol.hpp"
#include "sov/belt/stream_parser.hpp"
#include "sov/belt/usb.hpp"

namespace {

using namespace sov::belt;

void require(bool ok) {
  if (!ok) std::abort();
}

// A delivered frame must be intact; if it decodes, re-encoding must reproduce it byte for byte.
void check_delivered(std::span<const std::uint8_t> f) {
  const Result<FrameInfo> info = check_frame(f);
  require(info.ok() && info.value.size == f.size());
  static Message m;
  const Result<std::size_t> r = decode(f, m);
  if (!r.ok()) return;
  require(r.value == f.size());
  static std::uint8_t again[kMaxFrameSize];
  const Result<std::size_t> e = encode(m, again);
  require(e.ok() && e.value == f.size() && std::memcmp(again, f.data(), f.size()) == 0);
  // And every transport carries it through unchanged.
  static std::uint8_t wire[kMaxSerialFrameSize];
  const Result<std::size_t> s = serial_encode(f, wire);
  require(s.ok());
  static SerialDeframer serial;
  std::span<const std::uint8_t> out;
  serial.reset();
  require(serial.push({wire, s.value}, out) == s.value && out.size() == f.size() &&
          std::memcmp(out.data(), f.data(), f.size()) == 0);
}

void fuzz_decode(std::span<const std::uint8_t> data) {
  static Message m;
  const Result<std::size_t> r = decode(data, m);
  require(r.value <= data.size());
  if (r.ok()) check_delivered(data.first(r.value));
}

void fuzz_stream(std::span<const std::uint8_t> data, std::size_t chunk) {
  static StreamParser p;
  p.reset();
  std::span<const std::uint8_t> f;
  while (!data.empty()) {
    const std::size_t n = p.push(data.first(chunk < data.size() ? chunk : data.size()));
    data = data.subspan(n);
    while (p.next(f)) check_delivered(f);
  }
  while (p.flush(f)) check_delivered(f);
}

void fuzz_serial(std::span<const std::uint8_t> data) {
  static SerialDeframer d;
  d.reset();
  std::span<const std::uint8_t> f;
  while (!data.empty()) {
    const std::size_t n = d.push(data, f);
    require(n >= 1 && n <= data.size());
    data = data.subspan(n);
    if (!f.empty()) check_delivered(f);
  }
}

void fuzz_cobs(std::span<const std::uint8_t> data) {
  if (data.size() > 4096) data = data.first(4096);
  static std::uint8_t enc[cobs_max_encoded_size(4096)];
  static std::uint8_t dec[4096];
  const Result<std::size_t> e = cobs_encode(data, enc);
  require(e.ok() && e.value <= cobs_max_encoded_size(data.size()));
  require(std::memchr(enc, 0, e.value) == nullptr);
  const Result<std::size_t> d = cobs_decode({enc, e.value}, dec);
  require(d.ok() && d.value == data.size() && std::memcmp(dec, data.data(), data.size()) == 0);
  // Arbitrary bytes as a COBS block: either rejected or decoded within bounds.
  const Result<std::size_t> any = cobs_decode(data, dec);
  require(!any.ok() || any.value <= data.size());
}

// Input as CAN frames: [id selector][PCI+data length][data...].
void fuzz_can(std::span<const std::uint8_t> data) {
  static CanReassembler<2> r;
  while (data.size() >= 2) {
    const std::uint32_t id = kCanIdHostControl + (data[0] & 0x03);
    std::size_t len = data[1] % (kCanFdMtu + 1);
    data = data.subspan(2);
    if (len > data.size()) len = data.size();
    if (r.push(id, data.first(len)) == CanChannel::Event::kFrame) check_delivered(r.frame());
    data = data.subspan(len);
  }
}

// Input as USB packets: [length][bytes...], max packet size 64.
void fuzz_usb(std::span<const std::uint8_t> data) {
  static UsbBulkAssembler a(kUsbFullSpeedMps);
  a.reset();
  while (!data.empty()) {
    std::size_t len = data[0] % (kUsbFullSpeedMps + 2);
    data = data.subspan(1);
    if (len > data.size()) len = data.size();
    if (a.push(data.first(len)) == UsbBulkAssembler::Event::kFrame) check_delivered(a.frame());
    data = data.subspan(len);
  }
}

// Segments whatever decodes and reassembles it again, at both MTUs.
void fuzz_segment_round_trip(std::span<const std::uint8_t> data) {
  const Result<FrameInfo> info = check_frame(data);
  if (!info.ok()) return;
  const std::span<const std::uint8_t> f = data.first(info.value.size);
  for (const std::size_t mtu : {kCanClassicMtu, kCanFdMtu}) {
    CanSegmenter seg(f, mtu);
    static CanChannel ch;
    ch.reset();
    std::uint8_t buf[kCanFdMtu];
    int frames = 0;
    while (!seg.done()) {
      const Result<std::size_t> n = seg.next(buf);
      require(n.ok() && n.value >= 2 && n.value <= mtu);
      if (ch.push({buf, n.value}) == CanChannel::Event::kFrame) {
        ++frames;
        require(ch.frame().size() == f.size() && std::memcmp(ch.frame().data(), f.data(), f.size()) == 0);
      }
    }
    require(frames == 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  fuzz_decode(in);
  fuzz_stream(in, 1 + (size ? data[0] % 61 : 0));
  fuzz_stream(in, size ? size : 1);
  fuzz_serial(in);
  fuzz_cobs(in);
  fuzz_can(in);
  fuzz_usb(in);
  fuzz_segment_round_trip(in);
  return 0;
}
