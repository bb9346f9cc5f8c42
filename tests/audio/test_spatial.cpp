// The acceptance test of issue 6: an obstacle at +60 degrees gives a WAV whose right channel leads
// the left by the interaural delay (0.3-0.7 ms) and is louder; one straight ahead is balanced.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "audio_test_util.h"
#include "sov/audio/wav_file.h"
#include "test_support.h"

namespace sov::audio {
namespace {

using testing::frame_at;
using testing::object_at;

struct Interaural {
  double lag_ms = 0;    ///< > 0: the right channel leads
  double level_db = 0;  ///< right minus left
};

/// Cross-correlation of the two channels over lags within +-1.5 ms.
Interaural measure(const WavData& w, std::size_t from) {
  const std::size_t n = w.frames();
  const int max_lag = w.sample_rate * 15 / 10000;
  double best = -1e300;
  int best_lag = 0;
  for (int lag = -max_lag; lag <= max_lag; ++lag) {
    double c = 0;  // sum L[i] * R[i - lag]: peaks where the left is the right delayed by lag
    for (std::size_t i = from + max_lag; i + max_lag < n; ++i) {
      c += double(w.samples[2 * i]) * w.samples[2 * (i - lag) + 1];
    }
    if (c > best) {
      best = c;
      best_lag = lag;
    }
  }
  double el = 0, er = 0;
  for (std::size_t i = from; i < n; ++i) {
    el += double(w.samples[2 * i]) * w.samples[2 * i];
    er += double(w.samples[2 * i + 1]) * w.samples[2 * i + 1];
  }
  const Interaural m{1000.0 * best_lag / w.sample_rate, 10.0 * std::log10(er / el)};
  std::printf("interaural: right leads by %.3f ms, right louder by %.2f dB\n", m.lag_ms, m.level_db);
  return m;
}

WavData render_wav(double azimuth_deg, const char* name) {
  AudioConfig config;
  auto engine = AudioEngine::create(config);
  EXPECT_TRUE(engine) << (engine ? "" : engine.error().message);
  const auto path = std::filesystem::temp_directory_path() / name;
  WavFileSink sink(path, config.sample_rate);
  EXPECT_TRUE(sink.open());
  SceneAudioTrack track(**engine, sink);
  for (int i = 0; i < 15; ++i) {  // 0.5 s of frames at 30 Hz, the object steady at 2 m
    EXPECT_TRUE(track.add(frame_at(1'000'000'000 + i * 33'333'333LL, {object_at(1, azimuth_deg, 2.0)})));
  }
  EXPECT_TRUE(track.finish(0.1));
  auto w = read_wav(path);
  EXPECT_TRUE(w) << (w ? "" : w.error().message);
  std::filesystem::remove(path);
  return w ? *w : WavData{};
}

TEST(AudioSpatial, ObstacleAtPlus60RightLeadsAndIsLouder) {
  const WavData w = render_wav(60.0, "sov_audio_plus60.wav");
  ASSERT_EQ(w.sample_rate, 48000);
  ASSERT_EQ(w.channels, 2);
  const Interaural m = measure(w, 4800);
  EXPECT_GE(m.lag_ms, 0.3);
  EXPECT_LE(m.lag_ms, 0.7);
  EXPECT_GT(m.level_db, 3.0);
}

TEST(AudioSpatial, ObstacleAtMinus60LeftLeads) {
  const Interaural m = measure(render_wav(-60.0, "sov_audio_minus60.wav"), 4800);
  EXPECT_LE(m.lag_ms, -0.3);
  EXPECT_GE(m.lag_ms, -0.7);
  EXPECT_LT(m.level_db, -3.0);
}

TEST(AudioSpatial, SceneLogWithAnObstacleAtPlus60RendersRightLeading) {
  // The same check through the serialised scene log (FORMATS.md) and sov-audio-render.
  sov::test::TempDir tmp;
  {
    std::ofstream log(tmp / "scene.jsonl");
    for (int i = 0; i < 15; ++i) {
      log << scene::to_json_line(frame_at(i * 33'333'333LL, {object_at(4, 60.0, 2.0)})) << "\n";
    }
  }
  const auto r =
      sov::test::run_command((sov::test::bin_dir() / "sov-audio-render").string() + " " +
                                 (tmp / "scene.jsonl").string() + " --out " + (tmp / "a.wav").string(),
                             tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto w = read_wav(tmp / "a.wav");
  ASSERT_TRUE(w) << w.error().message;
  const Interaural m = measure(*w, 4800);
  EXPECT_GE(m.lag_ms, 0.3);
  EXPECT_LE(m.lag_ms, 0.7);
  EXPECT_GT(m.level_db, 3.0);
}

TEST(AudioSpatial, StraightAheadIsBalanced) {
  const Interaural m = measure(render_wav(0.0, "sov_audio_ahead.wav"), 4800);
  EXPECT_NEAR(m.lag_ms, 0.0, 1000.0 / 48000 + 1e-9);  // within one sample
  EXPECT_NEAR(m.level_db, 0.0, 1.0);
}

TEST(AudioSpatial, WavIsSampleAccurateWithSceneTimestamps) {
  AudioConfig config;
  auto engine = AudioEngine::create(config);
  ASSERT_TRUE(engine);
  const auto path = std::filesystem::temp_directory_path() / "sov_audio_timing.wav";
  WavFileSink sink(path, config.sample_rate);
  ASSERT_TRUE(sink.open());
  SceneAudioTrack track(**engine, sink);
  ASSERT_TRUE(track.add(frame_at(5'000'000'000, {})));                                    // silence
  ASSERT_TRUE(track.add(frame_at(5'000'000'000 + 123'456'789, {object_at(1, 0, 1.0)})));  // sound from here
  ASSERT_TRUE(track.finish(0.05));
  auto w = read_wav(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(w);
  const std::size_t start = (123'456'789LL * 48000 + 500'000'000) / 1'000'000'000;  // 5926
  for (std::size_t i = 0; i < start; ++i) ASSERT_EQ(w->samples[2 * i], 0.f) << i;
  double after = 0;
  for (std::size_t i = start; i < start + 480; ++i) after += std::abs(w->samples[2 * i]);
  EXPECT_GT(after, 0.0);
  EXPECT_EQ(w->frames(), start + 2400);
}

TEST(AudioSpatial, RenderingIsDeterministic) {
  const WavData a = render_wav(30.0, "sov_audio_det_a.wav");
  const WavData b = render_wav(30.0, "sov_audio_det_b.wav");
  EXPECT_EQ(a.samples, b.samples);
}

}  // namespace
}  // namespace sov::audio
