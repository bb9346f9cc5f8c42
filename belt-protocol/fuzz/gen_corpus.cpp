// Regenerates the seed corpus:   c++ -std=c++20 -I../include gen_corpus.cpp ../src/*.cpp -o /tmp/gen &&
// /tmp/gen corpus      (files: valid frames of each type, framed per transport, plus corrupted ones).
#include <cstdio>
#include <string>
#include <vector>

#include "sov/belt/can.hpp"
#include "sov/belt/cobs.hpp"
#include "sov/belt/protocol.hpp"
#include "sov/belt/usb.hpp"

using namespace sov::belt;
using Bytes = std::vector<std::uint8_t>;

static std::string g_dir;

static void put(const std::string& name, const Bytes& b) {
  FILE* f = std::fopen((g_dir + "/" + name).c_str(), "wb");
  if (!f) return;
  std::fwrite(b.data(), 1, b.size(), f);
  std::fclose(f);
}

template <typename Body>
static Bytes frame(std::uint16_t seq, const Body& body) {
  Bytes out(kMaxFrameSize);
  out.resize(encode(seq, body, out).value);
  return out;
}

static Bytes serial(const Bytes& f) {
  Bytes out(kMaxSerialFrameSize);
  out.resize(serial_encode(f, out).value);
  return out;
}

// In the fuzzer's CAN layout: [id selector][length][data].
static Bytes can(const Bytes& f, std::size_t mtu, std::uint8_t id) {
  Bytes out;
  CanSegmenter s(f, mtu);
  std::uint8_t buf[kCanFdMtu];
  while (!s.done()) {
    const std::size_t n = s.next(buf).value;
    out.push_back(id);
    out.push_back(static_cast<std::uint8_t>(n));
    out.insert(out.end(), buf, buf + n);
  }
  return out;
}

// In the fuzzer's USB layout: [length][packet].
static Bytes usb(const Bytes& f, std::size_t mps) {
  Bytes out;
  UsbPacketizer p(f, mps);
  std::span<const std::uint8_t> pkt;
  while (p.next(pkt)) {
    out.push_back(static_cast<std::uint8_t>(pkt.size()));
    out.insert(out.end(), pkt.begin(), pkt.end());
  }
  return out;
}

int main(int argc, char** argv) {
  g_dir = argc > 1 ? argv[1] : "corpus";
  SceneFrame s;
  s.capture_time_us = 123456789;
  s.mode = Mode::kWalk;
  s.alerts = kAlertDropAhead;
  s.free_azimuth_cdeg = -1200;
  s.free_distance_mm = 3000;
  s.object_count = 3;
  s.objects[0] = {1, ObjectClass::kPerson, kObjDynamic, 4500, 0, 2500, 600, 1750, 200, 230};
  s.objects[1] = {2, ObjectClass::kHole, kObjNegative, -18000, -9000, 800, 500, 0, 255, 100};
  s.objects[2] = {3, ObjectClass::kSign, kObjHeadHeight, 18000, 9000, kDistanceUnknown, 0, 0, 0, 0};
  SceneFrame full = s;
  full.object_count = kMaxObjects;
  for (std::size_t i = 0; i < kMaxObjects; ++i) full.objects[i] = s.objects[i % 3];
  const Bytes scene = frame(1, s), scene_full = frame(2, full), scene_empty = frame(3, SceneFrame{});
  const Bytes hb = frame(4, Heartbeat{1000, HostState::kRunning, 1, 1});
  const Bytes cfg = frame(5, Config{});
  const Bytes st = frame(6, BeltStatus{});
  const Bytes ack = frame(7, Ack{3, AckStatus::kOk, 5, 1, 1});
  const std::vector<std::pair<std::string, Bytes>> all = {{"scene", scene},
                                                          {"scene_full", scene_full},
                                                          {"scene_empty", scene_empty},
                                                          {"heartbeat", hb},
                                                          {"config", cfg},
                                                          {"status", st},
                                                          {"ack", ack}};
  for (const auto& [name, f] : all) {
    put("raw_" + name, f);
    put("serial_" + name, serial(f));
    put("can_" + name, can(f, kCanClassicMtu, 0));
    put("canfd_" + name, can(f, kCanFdMtu, 1));
    put("usb_" + name, usb(f, kUsbFullSpeedMps));
  }
  Bytes stream = {0x00, 0x53, 0x12};
  for (const auto& [name, f] : all) stream.insert(stream.end(), f.begin(), f.end());
  put("raw_stream_with_garbage", stream);
  Bytes flipped = scene;
  flipped[20] ^= 0x08;
  put("corrupt_bitflip", flipped);
  put("corrupt_truncated", Bytes(scene.begin(), scene.begin() + 30));
  Bytes v2 = hb;
  v2[2] = 2;
  put("corrupt_version2", v2);
  Bytes unk = hb;
  unk[3] = 0x55;
  put("corrupt_unknown_type", unk);
  Bytes biglen = hb;
  biglen[6] = 0xFF, biglen[7] = 0x03;
  put("corrupt_length", biglen);
  Bytes ser = serial(scene);
  ser[5] = 0;
  put("corrupt_serial_zero", ser);
  Bytes canlost = can(scene, kCanClassicMtu, 0);
  canlost.erase(canlost.begin() + 20, canlost.begin() + 30);
  put("corrupt_can_lost", canlost);
  return 0;
}
