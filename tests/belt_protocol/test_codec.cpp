// Golden byte vectors (hand-derived from docs/belt-protocol.md; CRCs from an independent bitwise
// CRC-16/CCITT-FALSE), round trips, boundaries and the version / unknown-type rules.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "sov/belt/crc16.hpp"
#include "sov/belt/protocol.hpp"
#include "sov/belt/quantise.hpp"
#include "test_util.hpp"

namespace sov::belt {
namespace {

using test::Bytes;
using test::encode_vec;

const Bytes kGoldenHeartbeat = {0x53, 0x56, 0x01, 0x02, 0x02, 0x01, 0x07, 0x00, 0x78,
                                0x56, 0x34, 0x12, 0x01, 0x01, 0x01, 0x20, 0x9F};
const Bytes kGoldenConfig = {0x53, 0x56, 0x01, 0x03, 0x07, 0x00, 0x08, 0x00, 0x02,
                             0x0A, 0xC8, 0x03, 0xF4, 0x01, 0x0A, 0x00, 0x46, 0xC5};
const Bytes kGoldenAck = {0x53, 0x56, 0x01, 0x82, 0x10, 0x00, 0x06, 0x00,
                          0x03, 0x00, 0x07, 0x00, 0x01, 0x01, 0x62, 0x88};
const Bytes kGoldenStatus = {0x53, 0x56, 0x01, 0x81, 0x03, 0x02, 0x1C, 0x00, 0x01, 0x02, 0x04, 0x03, 0x01,
                             0x01, 0x10, 0x00, 0xB0, 0xB9, 0xCA, 0x08, 0x05, 0x00, 0x00, 0x00, 0x3B, 0x01,
                             0x3C, 0x0F, 0x50, 0x02, 0x01, 0x00, 0x02, 0x00, 0x00, 0xFF, 0x0E, 0x6A};
const Bytes kGoldenScene = {
    0x53, 0x56, 0x01, 0x01, 0x01, 0x00, 0x31, 0x00,                          // header, 49-byte payload
    0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11, 0x00, 0x23, 0x00, 0x01, 0x03,  // time, age, mode, alerts
    0xF2, 0xF9, 0xA0, 0x0F, 0x02,                                            // free dir, count
    0x02, 0x01, 0x01, 0x01, 0x94, 0x11, 0x06, 0xFF, 0xC4, 0x09, 0x58, 0x02, 0xD6, 0x06, 0xC8, 0xE6, 0x07,
    0x00, 0x0B, 0x04, 0xB0, 0xB9, 0xD8, 0xDC, 0xFF, 0xFF, 0x00, 0x00, 0x00, 0x00, 0xFF, 0x00, 0xEB, 0xCD};

SceneFrame golden_scene() {
  SceneFrame s;
  s.capture_time_us = 0x0011223344556677ull;
  s.age_ms = 35;
  s.mode = Mode::kWalk;
  s.alerts = kAlertDropAhead | kAlertHeadHeight;
  s.free_azimuth_cdeg = -1550;
  s.free_distance_mm = 4000;
  s.object_count = 2;
  s.objects[0] = {0x0102, ObjectClass::kPerson, kObjDynamic, 4500, -250, 2500, 600, 1750, 200, 230};
  s.objects[1] = {7, ObjectClass::kHole, kObjNegative, -18000, -9000, kDistanceUnknown, 0, 0, 255, 0};
  return s;
}

BeltStatus golden_status() {
  BeltStatus b;
  b.fw_major = 1;
  b.fw_minor = 2;
  b.fw_patch = 0x0304;
  b.actuator_count = 16;
  b.layout = Layout::kSingleRow;
  b.first_azimuth_cdeg = -18000;
  b.spacing_cdeg = 2250;
  b.motor_faults = 0x5;
  b.temperature_ddegc = 315;
  b.battery_mv = 3900;
  b.battery_percent = 80;
  b.flags = kBeltLinkOk;
  b.rx_crc_errors = 1;
  b.rx_rejected = 2;
  b.pattern_set = PatternSet::kDirectional;
  b.intensity_max = 255;
  return b;
}

Config golden_config() {
  Config c;
  c.pattern_set = PatternSet::kSparse;
  c.intensity_min = 10;
  c.intensity_max = 200;
  c.max_active = 3;
  c.link_timeout_ms = 500;
  c.status_period_ds = 10;
  return c;
}

// Re-seals a hand-edited frame with a correct CRC.
void reseal(Bytes& f) {
  const std::uint16_t c = crc16(std::span<const std::uint8_t>(f).first(f.size() - 2));
  f[f.size() - 2] = static_cast<std::uint8_t>(c);
  f[f.size() - 1] = static_cast<std::uint8_t>(c >> 8);
}

TEST(BeltCrc, CheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc16({reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)}), 0x29B1);
  EXPECT_EQ(crc16({}), 0xFFFF);
}

TEST(BeltCodec, GoldenHeartbeat) {
  Heartbeat hb{0x12345678, HostState::kRunning, 1, 1};
  EXPECT_EQ(encode_vec(0x0102, hb), kGoldenHeartbeat);
  Message m;
  const auto r = decode(kGoldenHeartbeat, m);
  ASSERT_TRUE(r.ok()) << to_string(r.error);
  EXPECT_EQ(r.value, kGoldenHeartbeat.size());
  EXPECT_EQ(m.type, MsgType::kHeartbeat);
  EXPECT_EQ(m.seq, 0x0102);
  EXPECT_EQ(m.heartbeat, hb);
}

TEST(BeltCodec, GoldenConfig) {
  EXPECT_EQ(encode_vec(7, golden_config()), kGoldenConfig);
  Message m;
  ASSERT_TRUE(decode(kGoldenConfig, m).ok());
  EXPECT_EQ(m.type, MsgType::kConfig);
  EXPECT_EQ(m.config, golden_config());
}

TEST(BeltCodec, GoldenAck) {
  Ack a{static_cast<std::uint8_t>(MsgType::kConfig), AckStatus::kOk, 7, 1, 1};
  EXPECT_EQ(encode_vec(0x10, a), kGoldenAck);
  Message m;
  ASSERT_TRUE(decode(kGoldenAck, m).ok());
  EXPECT_EQ(m.type, MsgType::kAck);
  EXPECT_EQ(m.ack, a);
}

TEST(BeltCodec, GoldenBeltStatus) {
  EXPECT_EQ(encode_vec(0x0203, golden_status()), kGoldenStatus);
  Message m;
  ASSERT_TRUE(decode(kGoldenStatus, m).ok());
  EXPECT_EQ(m.type, MsgType::kBeltStatus);
  EXPECT_EQ(m.status, golden_status());
}

TEST(BeltCodec, GoldenScene) {
  EXPECT_EQ(encode_vec(1, golden_scene()), kGoldenScene);
  Message m;
  const auto r = decode(kGoldenScene, m);
  ASSERT_TRUE(r.ok()) << to_string(r.error);
  EXPECT_EQ(m.type, MsgType::kScene);
  EXPECT_EQ(m.scene, golden_scene());
  EXPECT_EQ(m.scene.objects[2], SceneObject{});  // unused slots are cleared
}

TEST(BeltCodec, RandomRoundTrips) {
  std::mt19937 rng(1234);
  Message m;
  for (int i = 0; i < 2000; ++i) {
    const std::size_t n = rng() % (kMaxObjects + 1);
    const SceneFrame s = test::random_scene(rng, n);
    const Bytes f = encode_vec(static_cast<std::uint16_t>(i), s);
    ASSERT_EQ(f.size(), scene_frame_size(n));
    const auto r = decode(f, m);
    ASSERT_TRUE(r.ok()) << to_string(r.error);
    ASSERT_EQ(m.scene, s);
    ASSERT_EQ(m.seq, i);
    Bytes again(kMaxFrameSize);
    const auto e = encode(m, again);
    ASSERT_TRUE(e.ok());
    again.resize(e.value);
    ASSERT_EQ(again, f);
  }
}

TEST(BeltCodec, MaxObjectsAndExtremes) {
  SceneFrame s;
  s.capture_time_us = ~0ull;
  s.age_ms = 0xFFFF;
  s.mode = Mode::kSearch;
  s.alerts = kAlertsMask;
  s.free_azimuth_cdeg = kAzimuthMaxCdeg;
  s.free_distance_mm = 0xFFFF;
  s.object_count = kMaxObjects;
  for (std::size_t i = 0; i < kMaxObjects; ++i) {
    s.objects[i] = {static_cast<std::uint16_t>(0xFFFF - i),
                    ObjectClass{255},
                    kObjFlagsMask,
                    i % 2 ? kAzimuthMinCdeg : kAzimuthMaxCdeg,
                    i % 2 ? kElevationMinCdeg : kElevationMaxCdeg,
                    0xFFFF,
                    0xFFFF,
                    0xFFFF,
                    255,
                    255};
  }
  const Bytes f = encode_vec(0xFFFF, s);
  ASSERT_EQ(f.size(), kMaxMessageSizeV1);
  EXPECT_EQ(kMaxMessageSizeV1, 539u);
  Message m;
  ASSERT_TRUE(decode(f, m).ok());
  EXPECT_EQ(m.scene, s);

  s.object_count = kMaxObjects + 1;
  Bytes out(kMaxFrameSize);
  EXPECT_EQ(encode(0, s, out).error, Error::kBadValue);
  s.object_count = 1;
  s.objects[0].azimuth_cdeg = kAzimuthMaxCdeg + 1;
  EXPECT_EQ(encode(0, s, out).error, Error::kBadValue);
  s.objects[0].azimuth_cdeg = 0;
  s.objects[0].elevation_cdeg = kElevationMinCdeg - 1;
  EXPECT_EQ(encode(0, s, out).error, Error::kBadValue);
  s.objects[0].elevation_cdeg = 0;
  s.objects[0].flags = 0x08;
  EXPECT_EQ(encode(0, s, out).error, Error::kBadValue);
}

TEST(BeltCodec, EncodeNeedsRoom) {
  Bytes out(kGoldenHeartbeat.size() - 1);
  EXPECT_EQ(encode(0x0102, Heartbeat{0x12345678, HostState::kRunning, 1, 1}, out).error,
            Error::kBufferTooSmall);
  out.resize(kGoldenHeartbeat.size());
  EXPECT_TRUE(encode(0x0102, Heartbeat{0x12345678, HostState::kRunning, 1, 1}, out).ok());
}

TEST(BeltCodec, TruncatedAtEveryLength) {
  Message m;
  for (std::size_t n = 0; n < kGoldenScene.size(); ++n) {
    const auto r = decode(std::span<const std::uint8_t>(kGoldenScene).first(n), m);
    EXPECT_EQ(r.error, Error::kTruncated) << n;
  }
}

TEST(BeltCodec, EveryBitFlipIsRejected) {
  Message m;
  for (const Bytes* g : {&kGoldenScene, &kGoldenStatus, &kGoldenHeartbeat}) {
    for (std::size_t bit = 0; bit < g->size() * 8; ++bit) {
      Bytes f = *g;
      f[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      EXPECT_FALSE(decode(f, m).ok()) << "bit " << bit;
    }
  }
}

TEST(BeltCodec, UnknownVersionIsSkippedWithItsSize) {
  Bytes f = kGoldenHeartbeat;
  f[2] = 2;
  reseal(f);
  Message m;
  const auto r = decode(f, m);
  EXPECT_EQ(r.error, Error::kUnsupportedVersion);
  EXPECT_EQ(r.value, f.size());
  EXPECT_EQ(m.seq, 0x0102);
  // A future version may carry a longer payload; framing still holds up to kMaxPayloadAnyVersion.
  Bytes big(kMaxFrameSize, 0xAB);
  big[0] = kMagic0, big[1] = kMagic1, big[2] = 7, big[3] = 0x01, big[4] = 0, big[5] = 0;
  big[6] = static_cast<std::uint8_t>(kMaxPayloadAnyVersion), big[7] = kMaxPayloadAnyVersion >> 8;
  reseal(big);
  EXPECT_EQ(decode(big, m).error, Error::kUnsupportedVersion);
  big[6] += 1;  // 1025 bytes: beyond the framing limit for every version
  EXPECT_EQ(check_frame(big).error, Error::kBadLength);
}

TEST(BeltCodec, UnknownTypeIsSkippedWithItsSize) {
  Bytes f = kGoldenHeartbeat;
  f[3] = 0x42;
  reseal(f);
  Message m;
  const auto r = decode(f, m);
  EXPECT_EQ(r.error, Error::kUnknownType);
  EXPECT_EQ(r.value, f.size());
  const auto info = check_frame(f);
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info.value.type, 0x42);
}

TEST(BeltCodec, WrongLengthForTypeIsBadLength) {
  Bytes f = kGoldenScene;
  f[24] = 3;  // object_count no longer matches the payload length
  reseal(f);
  Message m;
  EXPECT_EQ(decode(f, m).error, Error::kBadLength);
  Bytes h = kGoldenHeartbeat;  // 7-byte heartbeat relabelled as an 8-byte config
  h[3] = static_cast<std::uint8_t>(MsgType::kConfig);
  reseal(h);
  EXPECT_EQ(decode(h, m).error, Error::kBadLength);
}

TEST(BeltCodec, OutOfRangeFieldsAreBadValue) {
  Message m;
  Bytes c = kGoldenConfig;
  c[15] = 1;  // reserved byte
  reseal(c);
  EXPECT_EQ(decode(c, m).error, Error::kBadValue);
  c = kGoldenConfig;
  c[9] = 201;  // intensity_min above intensity_max
  reseal(c);
  EXPECT_EQ(decode(c, m).error, Error::kBadValue);
  Bytes s = kGoldenScene;
  s[18] = kModeMax + 1;
  reseal(s);
  EXPECT_EQ(decode(s, m).error, Error::kBadValue);
  Bytes st = kGoldenStatus;
  st[20] = 0;
  st[22] = 0x01;  // fault bit 16 on a 16-actuator belt
  reseal(st);
  EXPECT_EQ(decode(st, m).error, Error::kBadValue);
  Config cfg = golden_config();
  cfg.link_timeout_ms = 99;
  EXPECT_EQ(validate(cfg), Error::kBadValue);
  Heartbeat hb{0, HostState::kRunning, 2, 1};
  EXPECT_EQ(validate(hb), Error::kBadValue);
}

TEST(BeltQuantise, RoundingAndClamping) {
  EXPECT_EQ(azimuth_to_cdeg(12.345f), 1235);
  EXPECT_EQ(azimuth_to_cdeg(-12.345f), -1235);
  EXPECT_EQ(azimuth_to_cdeg(0.004f), 0);
  EXPECT_EQ(azimuth_to_cdeg(0.006f), 1);
  EXPECT_EQ(azimuth_to_cdeg(180.0f), 18000);
  EXPECT_EQ(azimuth_to_cdeg(190.0f), -17000);  // wraps
  EXPECT_EQ(azimuth_to_cdeg(-190.0f), 17000);
  EXPECT_EQ(azimuth_to_cdeg(1e9f), 18000);  // clamps
  EXPECT_EQ(azimuth_to_cdeg(__builtin_nanf("")), 0);
  EXPECT_EQ(elevation_to_cdeg(95.0f), 9000);
  EXPECT_EQ(elevation_to_cdeg(-95.0f), -9000);
  EXPECT_EQ(distance_to_mm(1.2344f), 1234);
  EXPECT_EQ(distance_to_mm(1.2346f), 1235);
  EXPECT_EQ(distance_to_mm(-1.0f), 0);
  EXPECT_EQ(distance_to_mm(65.534f), 65534);
  EXPECT_EQ(distance_to_mm(70.0f), kDistanceUnknown);
  EXPECT_EQ(distance_to_mm(__builtin_nanf("")), kDistanceUnknown);
  EXPECT_EQ(size_to_mm(100.0f), 65535);
  EXPECT_EQ(fraction_to_u8(0.5f), 128);
  EXPECT_EQ(fraction_to_u8(2.0f), 255);
  EXPECT_FLOAT_EQ(cdeg_to_deg(-1550), -15.5f);
  EXPECT_FLOAT_EQ(mm_to_m(2500), 2.5f);
}

TEST(BeltCodec, ErrorNamesAreDistinct) {
  EXPECT_STREQ(to_string(Error::kBadCrc), "bad CRC");
  EXPECT_STRNE(to_string(Error::kTruncated), to_string(Error::kOverflow));
}

}  // namespace
}  // namespace sov::belt
