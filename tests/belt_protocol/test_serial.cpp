// COBS edge cases and the serial deframer.
#include <gtest/gtest.h>

#include <random>

#include "sov/belt/cobs.hpp"
#include "test_util.hpp"

namespace sov::belt {
namespace {

using test::Bytes;

Bytes cobs(const Bytes& in) {
  Bytes out(cobs_max_encoded_size(in.size()));
  const auto r = cobs_encode(in, out);
  EXPECT_TRUE(r.ok());
  out.resize(r.value);
  return out;
}

Bytes uncobs(const Bytes& in) {
  Bytes out(in.size());
  const auto r = cobs_decode(in, out);
  EXPECT_TRUE(r.ok()) << to_string(r.error);
  out.resize(r.value);
  return out;
}

TEST(BeltCobs, KnownVectors) {
  // The examples of Cheshire & Baker's paper (as tabulated on Wikipedia).
  EXPECT_EQ(cobs({}), (Bytes{0x01}));
  EXPECT_EQ(cobs({0x00}), (Bytes{0x01, 0x01}));
  EXPECT_EQ(cobs({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01}));
  EXPECT_EQ(cobs({0x00, 0x11, 0x00}), (Bytes{0x01, 0x02, 0x11, 0x01}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(cobs({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
}

TEST(BeltCobs, RunsOf254And255NonZeroBytes) {
  for (const std::size_t n : {253u, 254u, 255u, 508u, 509u}) {
    Bytes in(n);
    for (std::size_t i = 0; i < n; ++i) in[i] = static_cast<std::uint8_t>(1 + i % 255);
    const Bytes enc = cobs(in);
    EXPECT_EQ(enc[0], n >= 254 ? 0xFF : n + 1) << n;
    EXPECT_LE(enc.size(), cobs_max_encoded_size(n));
    EXPECT_EQ(std::count(enc.begin(), enc.end(), 0), 0);
    EXPECT_EQ(uncobs(enc), in) << n;
  }
  Bytes in(254, 0x01);
  Bytes enc = cobs(in);
  ASSERT_EQ(enc.size(), 256u);  // FF + 254 bytes + 01
  EXPECT_EQ(enc.back(), 0x01);
  enc.pop_back();  // the trailing empty group is optional on decode
  EXPECT_EQ(uncobs(enc), in);
}

TEST(BeltCobs, AllZerosAndRandomRoundTrip) {
  EXPECT_EQ(cobs(Bytes(5, 0)), Bytes(6, 0x01));
  std::mt19937 rng(3);
  for (int i = 0; i < 500; ++i) {
    Bytes in(rng() % 1100);
    for (auto& b : in) b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
    const Bytes enc = cobs(in);
    ASSERT_EQ(std::count(enc.begin(), enc.end(), 0), 0);
    ASSERT_EQ(uncobs(enc), in);
    Bytes inplace = enc;  // decoding in place
    const auto r = cobs_decode(inplace, inplace);
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(Bytes(inplace.begin(), inplace.begin() + r.value), in);
  }
}

TEST(BeltCobs, RejectsMalformedAndShortBuffers) {
  Bytes out(16);
  EXPECT_EQ(cobs_decode(Bytes{0x05, 0x11, 0x22}, out).error, Error::kBadValue);  // code runs past end
  EXPECT_EQ(cobs_decode(Bytes{0x03, 0x11, 0x00}, out).error, Error::kBadValue);  // zero inside
  EXPECT_EQ(cobs_decode(Bytes{0x00}, out).error, Error::kBadValue);
  Bytes tiny(2);
  EXPECT_EQ(cobs_decode(Bytes{0x05, 0x11, 0x22, 0x33, 0x44}, tiny).error, Error::kBufferTooSmall);
  EXPECT_EQ(cobs_encode(Bytes{0x11, 0x22, 0x33}, tiny).error, Error::kBufferTooSmall);
  EXPECT_EQ(serial_encode(Bytes{0x11}, {}).error, Error::kBufferTooSmall);
}

TEST(BeltSerial, GoldenHeartbeatOnTheWire) {
  const Bytes wire = {0x08, 0x53, 0x56, 0x01, 0x02, 0x02, 0x01, 0x07, 0x0A, 0x78,
                      0x56, 0x34, 0x12, 0x01, 0x01, 0x01, 0x20, 0x9F, 0x00};
  const Bytes frame = test::encode_vec(0x0102, Heartbeat{0x12345678, HostState::kRunning, 1, 1});
  Bytes out(kMaxSerialFrameSize);
  const auto r = serial_encode(frame, out);
  ASSERT_TRUE(r.ok());
  out.resize(r.value);
  EXPECT_EQ(out, wire);
}

// Feeds the wire in chunks and returns the sequence numbers of the frames that came out.
std::vector<std::uint16_t> deframe(SerialDeframer& d, const Bytes& wire, std::size_t chunk) {
  std::vector<std::uint16_t> seqs;
  std::span<const std::uint8_t> rest(wire);
  Message m;
  while (!rest.empty()) {
    std::span<const std::uint8_t> frame;
    const std::size_t n = d.push(rest.first(std::min(chunk, rest.size())), frame);
    rest = rest.subspan(n);
    if (!frame.empty()) {
      EXPECT_TRUE(decode(frame, m).ok());
      seqs.push_back(m.seq);
    }
  }
  return seqs;
}

Bytes serial(const Bytes& frame) {
  Bytes out(kMaxSerialFrameSize);
  out.resize(serial_encode(frame, out).value);
  return out;
}

TEST(BeltSerial, ChunkedWithGarbageAndBitFlips) {
  std::mt19937 rng(4);
  const Bytes big = serial(test::encode_vec(1, test::random_scene(rng, kMaxObjects)));
  Bytes flipped = serial(test::encode_vec(2, test::random_scene(rng, 6)));
  flipped[9] ^= 0x10;
  Bytes wire = {0xAA, 0xBB, 0x00, 0x00};  // line noise, then idle delimiters
  for (const Bytes& part : {big, flipped, serial(test::heartbeat_frame(3)), Bytes{0x12, 0x34}, Bytes{0x00},
                            serial(test::heartbeat_frame(4))}) {
    wire.insert(wire.end(), part.begin(), part.end());
  }
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{13}, std::size_t{4096}}) {
    SerialDeframer d;
    EXPECT_EQ(deframe(d, wire, chunk), (std::vector<std::uint16_t>{1, 3, 4})) << chunk;
    EXPECT_EQ(d.stats().frames, 3u);
    EXPECT_EQ(d.stats().frame_errors + d.stats().cobs_errors, 3u);  // AA BB, the flipped frame, 12 34
  }
}

TEST(BeltSerial, TruncatedFrameLosesOnlyItself) {
  const Bytes a = serial(test::heartbeat_frame(1));
  for (std::size_t cut = 1; cut < a.size() - 1; ++cut) {
    Bytes wire(a.begin(), a.begin() + cut);
    wire.push_back(0x00);  // the sender was reset mid-frame and started a new one
    const Bytes b = serial(test::heartbeat_frame(2));
    wire.insert(wire.end(), b.begin(), b.end());
    SerialDeframer d;
    EXPECT_EQ(deframe(d, wire, 5), (std::vector<std::uint16_t>{2})) << cut;
  }
}

TEST(BeltSerial, OverlongBlockOverflowsAndResynchronises) {
  Bytes wire(kMaxSerialFrameSize + 10, 0x11);
  wire.push_back(0x00);
  const Bytes b = serial(test::heartbeat_frame(7));
  wire.insert(wire.end(), b.begin(), b.end());
  SerialDeframer d;
  EXPECT_EQ(deframe(d, wire, 100), (std::vector<std::uint16_t>{7}));
  EXPECT_EQ(d.stats().overflows, 1u);
}

}  // namespace
}  // namespace sov::belt
