// Encodings: the number of sources, urgency order, scanning timing, alerts pre-empting, the beacon,
// and smooth movement (a filter change crossfades: no discontinuity).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "audio_test_util.h"
#include "sov/audio/scene_encoder.h"
#include "sov/audio/scene_renderer.h"

namespace sov::audio {
namespace {

using testing::frame_at;
using testing::object_at;

TEST(AudioEncoder, KeepsTheNearestUpToMaxSourcesNearestFirst) {
  AudioConfig c;
  c.max_sources = 3;
  std::vector<scene::SceneObject> objects;
  for (int i = 0; i < 8; ++i) objects.push_back(object_at(i + 1, -40 + 10 * i, 8.0 - i));
  SoundScene s;
  encode_scene(frame_at(0, objects), c, false, s);
  ASSERT_EQ(s.count, 3u);
  EXPECT_EQ(s.sources[0].key, 8);
  EXPECT_EQ(s.sources[1].key, 7);
  EXPECT_EQ(s.sources[2].key, 6);
  EXPECT_NEAR(s.sources[0].direction.azimuth_deg, 30.0, 1e-9);
  EXPECT_GT(s.sources[0].gain, s.sources[2].gain);          // nearer is louder
  EXPECT_GT(s.sources[0].pulse_hz, s.sources[2].pulse_hz);  // and faster
}

TEST(AudioEncoder, ClassesGetTheirTimbre) {
  AudioConfig c;
  auto wall = object_at(1, 0, 2, scene::ObjectClass::kWall);
  auto dyn = object_at(2, 0, 3);
  dyn.dynamic = true;
  auto hole = object_at(3, 0, 5, scene::ObjectClass::kNegative);  // beyond alert range
  SoundScene s;
  encode_scene(frame_at(0, {wall, dyn, hole}), c, false, s);
  ASSERT_EQ(s.count, 3u);
  EXPECT_EQ(s.sources[0].kind, SoundKind::kWall);
  EXPECT_EQ(s.sources[1].kind, SoundKind::kDynamic);
  EXPECT_EQ(s.sources[2].kind, SoundKind::kNegative);
}

TEST(AudioEncoder, ElevationIsTheObjectsTrueElevation) {
  auto o = object_at(1, 0, 2.0);
  o.center[1] = -2.0;  // 2 m up (y down), 2 m ahead: +45 degrees
  SoundScene s;
  encode_scene(frame_at(0, {o}), AudioConfig{}, false, s);
  ASSERT_EQ(s.count, 1u);
  EXPECT_NEAR(s.sources[0].direction.elevation_deg, 45.0, 1e-9);
}

TEST(AudioEncoder, AlertsPreEmptAndTheBeaconComesOnRequest) {
  AudioConfig c;
  scene::SceneFrame f =
      frame_at(0, {object_at(1, 0, 1.0), object_at(2, 20, 2.0, scene::ObjectClass::kNegative)});
  f.free_space = scene::FreeSpace{-15.0, 6.0, 1.0};
  SoundScene s;
  encode_scene(f, c, true, s);
  ASSERT_EQ(s.count, 1u);  // only the alert: no obstacle, no beacon
  EXPECT_TRUE(s.sources[0].alert);
  EXPECT_EQ(s.sources[0].kind, SoundKind::kAlert);
  f.objects.pop_back();
  encode_scene(f, c, false, s);
  ASSERT_EQ(s.count, 1u);  // beacon not requested, not continuous
  encode_scene(f, c, true, s);
  ASSERT_EQ(s.count, 2u);
  EXPECT_EQ(s.sources[1].kind, SoundKind::kBeacon);
  EXPECT_NEAR(s.sources[1].direction.azimuth_deg, -15.0, 1e-9);
}

TEST(AudioEncoder, HeadHeightObjectsNearbyAreAlertsFarOnesAreNot) {
  AudioConfig c;
  auto branch = object_at(1, 10, 1.5);
  branch.head_height = true;
  auto far_branch = object_at(2, -10, 6.0);
  far_branch.head_height = true;
  SoundScene s;
  encode_scene(frame_at(0, {far_branch, object_at(3, 0, 1.0)}), c, false, s);
  ASSERT_EQ(s.count, 2u);
  EXPECT_FALSE(s.sources[0].alert || s.sources[1].alert);
  EXPECT_EQ(s.sources[1].kind, SoundKind::kHeadHeight);  // its own timbre, by distance
  encode_scene(frame_at(0, {far_branch, object_at(3, 0, 1.0), branch}), c, false, s);
  ASSERT_EQ(s.count, 1u);
  EXPECT_TRUE(s.sources[0].alert);
  EXPECT_EQ(s.sources[0].key, 1);
}

/// First frame at or after `from` whose 32-sample mean |x| (both ears) passes `threshold`.
std::size_t onset(const std::vector<float>& x, std::size_t from, double threshold) {
  for (std::size_t i = from; i + 32 < x.size() / 2; ++i) {
    double s = 0;
    for (std::size_t k = i; k < i + 32; ++k) s += std::abs(x[2 * k]) + std::abs(x[2 * k + 1]);
    if (s / 64 > threshold) return i;
  }
  return x.size();
}

TEST(AudioScanning, EachObjectSoundsWhenTheSphereReachesItWithinOneBlock) {
  AudioConfig c;
  c.mode = EncodingMode::kScanning;
  c.scan_speed_mps = 5.0;
  c.scan_range_m = 6.0;
  c.scan_ping_s = 0.08;
  auto engine = AudioEngine::create(c);
  ASSERT_TRUE(engine);
  const std::vector<double> distances = {1.0, 2.5, 4.2};
  std::vector<scene::SceneObject> objects;
  for (std::size_t i = 0; i < distances.size(); ++i) {
    objects.push_back(object_at(static_cast<int>(i) + 1, -30.0 + 30.0 * i, distances[i]));
  }
  (*engine)->submit(frame_at(0, objects));
  const auto out = testing::render(**engine, static_cast<std::size_t>(1.2 * c.sample_rate));  // one sweep
  // The envelope needs ~2 ms to pass the threshold and KEMAR's responses start ~1 ms late: allowed
  // beyond the one block of the sphere's resolution.
  const std::size_t slack = static_cast<std::size_t>(c.block_frames) + c.sample_rate * 3 / 1000;
  std::size_t from = 0;
  for (double d : distances) {
    const auto expected = static_cast<std::size_t>(d / c.scan_speed_mps * c.sample_rate);
    const std::size_t at = onset(out, from, 0.01);
    EXPECT_GE(at + 32, expected) << d << " m";  // the 32-sample window may reach it from before
    EXPECT_LE(at, expected + slack) << d << " m";
    from = expected + static_cast<std::size_t>(c.scan_ping_s * c.sample_rate) + 2000;  // past the ping
  }
}

TEST(AudioAlerts, NegativeObstacleAlertStartsWithin100msAndPreEmpts) {
  AudioConfig c;
  auto both = AudioEngine::create(c);
  auto alone = AudioEngine::create(c);
  ASSERT_TRUE(both && alone);
  const auto obstacle = object_at(1, -30, 1.5);
  const auto hole = object_at(2, 20, 2.0, scene::ObjectClass::kNegative);
  // Both engines: 0.2 s of silence. Then `both` hears an obstacle for 0.2 s and then the frame that
  // reports the hole; `alone` hears the hole at the same sample with nothing before.
  testing::render(**both, 9600);
  testing::render(**alone, 9600);
  (*both)->submit(frame_at(0, {obstacle}));
  auto before = testing::render(**both, 9600);
  testing::render(**alone, 9600);
  EXPECT_GT(testing::rms(before, 0, 0, 9600), 1e-3);
  (*both)->submit(frame_at(1, {obstacle, hole}));
  (*alone)->submit(frame_at(1, {hole}));
  const auto with = testing::render(**both, 24000);
  const auto ref = testing::render(**alone, 24000);
  // The alert's onset, measured where nothing else sounds (`with` still has the obstacle's
  // 2 ms fade at the start); from 40 ms on the two are the same samples (checked below).
  const std::size_t start = onset(ref, 0, 0.01);
  std::printf("alert audible %.1f ms after the frame\n", 1000.0 * static_cast<double>(start) / c.sample_rate);
  EXPECT_LT(start, static_cast<std::size_t>(c.sample_rate / 10));  // within 100 ms of the frame
  // Pre-empted: once the obstacle has faded (40 ms), what is heard is the alert alone.
  double max_diff = 0;
  for (std::size_t i = 2 * 1920; i < with.size(); ++i)
    max_diff = std::max<double>(max_diff, std::abs(with[i] - ref[i]));
  EXPECT_LT(max_diff, 1e-4);
}

TEST(AudioMovement, FilterChangeCrossfadesWithoutDiscontinuity) {
  AudioConfig c;
  c.sound_set[0].noise = 0;  // a clean harmonic tone: any click stands out
  c.sound_set[0].harmonics = 1;
  c.sound_set[0].base_hz = 2000;         // high enough for the head to shadow it
  c.near_pulse_hz = c.far_pulse_hz = 0;  // steady: no pulses
  // The largest sample-to-sample step of the right ear in [from, to).
  const auto max_step = [](const std::vector<float>& x, std::size_t from, std::size_t to) {
    double m = 0;
    for (std::size_t i = std::max<std::size_t>(from, 1); i < to; ++i) {
      m = std::max<double>(m, std::abs(x[2 * i + 1] - x[2 * i - 1]));
    }
    return m;
  };
  // Hard left for 0.2 s, then hard right: the right ear gets much louder.
  const auto move = [&](const AudioConfig& config) {
    auto engine = AudioEngine::create(config);
    EXPECT_TRUE(engine);
    (*engine)->submit(frame_at(0, {object_at(1, -80, 2.0)}));
    auto out = testing::render(**engine, 9600);
    (*engine)->submit(frame_at(1, {object_at(1, 80, 2.0)}));
    auto after = testing::render(**engine, 4800);
    out.insert(out.end(), after.begin(), after.end());
    return out;
  };
  const auto smooth = move(c);
  const double quiet_steady = max_step(smooth, 4800, 9600);
  const double loud_steady = max_step(smooth, 9600 + 2400, 9600 + 4800);
  const double change = max_step(smooth, 9600, 9600 + 2400);
  EXPECT_GT(loud_steady, 2 * quiet_steady);  // the move is heard in level
  EXPECT_LE(change, 1.05 * loud_steady);     // but without a click
  // The same move with a one-sample "crossfade" (a hard switch of filters) does click: the check
  // above would see one.
  AudioConfig hard = c;
  hard.block_frames = 1;
  const auto clicked = move(hard);
  EXPECT_GT(max_step(clicked, 9600, 9600 + 2400), 1.05 * max_step(clicked, 9600 + 2400, 9600 + 4800));
}

}  // namespace
}  // namespace sov::audio
