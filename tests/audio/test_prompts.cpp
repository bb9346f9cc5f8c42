// Spoken prompts: cached, queued, one after the other (never overlapping), ducking the scene.

#include <gtest/gtest.h>

#include "audio_test_util.h"
#include "sov/audio/prompt_player.h"

namespace sov::audio {
namespace {

TEST(AudioPrompts, QueuedPromptsPlayOneAfterTheOther) {
  auto synth = make_speech_synth("fake");
  ASSERT_TRUE(synth);
  auto player = PromptPlayer::create(**synth, 48000, 1.0f);
  ASSERT_TRUE(player);
  PromptPlayer& p = **player;
  ASSERT_TRUE(p.request(Prompt::kReady));
  ASSERT_TRUE(p.request(Prompt::kBeltDisconnected));
  ASSERT_TRUE(p.request(Prompt::kLowBattery));
  const std::size_t total =
      p.length(Prompt::kReady) + p.length(Prompt::kBeltDisconnected) + p.length(Prompt::kLowBattery);
  std::vector<float> out(2 * (total + 4800), 0.f);
  for (std::size_t done = 0; done < out.size() / 2; done += 256) {
    p.mix(out.data() + 2 * done, std::min<std::size_t>(256, out.size() / 2 - done));
  }
  EXPECT_EQ(p.prompts_started(), 3u);
  EXPECT_FALSE(p.speaking());
  // The fake voice peaks at 0.5: overlapping prompts would add up beyond it.
  float peak = 0;
  for (float v : out) peak = std::max(peak, std::abs(v));
  EXPECT_LE(peak, 0.5f + 1e-6f);
  // Back to back: sound up to `total`, silence after it.
  std::size_t last = 0;
  for (std::size_t i = 0; i < out.size() / 2; ++i) {
    if (out[2 * i] != 0.f) last = i;
  }
  EXPECT_LT(last, total);
  EXPECT_GT(last, total - 48);
}

TEST(AudioPrompts, ScenesAreDuckedWhileSpeaking) {
  AudioConfig c;
  auto quiet = AudioEngine::create(c);
  auto spoken = AudioEngine::create(c);
  ASSERT_TRUE(quiet && spoken);
  auto synth = make_speech_synth("fake");
  ASSERT_TRUE(synth);
  auto player = PromptPlayer::create(**synth, c.sample_rate, 0.0f);  // silent voice: only the duck is heard
  ASSERT_TRUE(player);
  (*spoken)->set_prompt_player(player->get());
  for (auto* e : {quiet->get(), spoken->get()})
    e->submit(testing::frame_at(0, {testing::object_at(1, 0, 3.0)}));
  (*player)->request(Prompt::kFault);
  const auto a = testing::render(**quiet, 24000);
  const auto b = testing::render(**spoken, 24000);
  const double ratio = testing::rms(b, 0, 12000, 24000) / testing::rms(a, 0, 12000, 24000);
  EXPECT_NEAR(ratio, c.prompt_duck_gain, 0.05);
}

TEST(AudioPrompts, AlertsHoldThePromptsBack) {
  AudioConfig c;
  auto e = testing::speaking_engine(c, 1.0f);
  ASSERT_TRUE(e) << e.error().message;
  e->engine->submit(testing::frame_at(0, {testing::object_at(1, 0, 1.0, scene::ObjectClass::kNegative)}));
  e->prompts->request(Prompt::kLowBattery);
  testing::render(*e->engine, 24000);
  EXPECT_EQ(e->prompts->prompts_started(), 0u) << "no prompt over an alert";
  e->engine->submit(testing::frame_at(1, {}));  // the hole is gone
  testing::render(*e->engine, 24000);
  EXPECT_EQ(e->prompts->prompts_started(), 1u);
}

TEST(AudioPrompts, EspeakSynthesisesEveryPrompt) {
  auto synth = make_speech_synth("espeak");
  if (!synth) GTEST_SKIP() << synth.error().message;
  auto player = PromptPlayer::create(**synth, 48000, 1.0f);
  ASSERT_TRUE(player) << player.error().message;
  for (std::size_t i = 0; i < kPromptCount; ++i) {
    const auto n = (*player)->length(static_cast<Prompt>(i));
    EXPECT_GT(n, 48000u / 5) << prompt_text(static_cast<Prompt>(i));  // > 0.2 s of speech
    EXPECT_LT(n, 48000u * 4) << prompt_text(static_cast<Prompt>(i));
  }
}

}  // namespace
}  // namespace sov::audio
