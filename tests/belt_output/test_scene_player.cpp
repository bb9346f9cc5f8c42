#include <gtest/gtest.h>

#include "link_rig.h"
#include "sov/belt_output/scene_player.h"

namespace sov::belt_output {
namespace {

using std::chrono::milliseconds;

std::vector<scene::SceneFrame> frames_at_15hz(int n) {
  std::vector<scene::SceneFrame> frames(n);
  for (int i = 0; i < n; ++i) {
    frames[i].t = 5'000'000'000LL + i * 1'000'000'000LL / 15;
    frames[i].free_space = scene::FreeSpace{0, 4, 1};
    scene::SceneObject o;
    o.id = 1;
    o.center[0] = 1.7;
    o.center[2] = 1.0;  // +60 deg
    o.distance_m = 2.0;
    frames[i].objects.push_back(o);
  }
  return frames;
}

BeltLinkConfig no_config() {
  BeltLinkConfig c;
  c.belt_config.reset();
  return c;
}

TEST(ScenePlayer, OffersEachFrameAtItsRecordedOffsetFromTheStart) {
  testing::LinkRig r(no_config());
  ScenePlayer player(frames_at_15hz(15));
  const Clock::time_point start{std::chrono::seconds(100)};
  Clock::time_point now = start;
  while (player.step(*r.link, now)) now = player.next_wakeup(*r.link, now);
  EXPECT_EQ(player.frames_offered(), 15u);
  const auto scenes = r.of(belt::MsgType::kScene);
  ASSERT_EQ(scenes.size(), 15u);
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    EXPECT_EQ(scenes[i]->at,
              start + std::chrono::nanoseconds(static_cast<std::int64_t>(i) * 1'000'000'000LL / 15));
    EXPECT_EQ(scenes[i]->message.scene.age_ms, 0);
    EXPECT_EQ(scenes[i]->message.scene.objects[0].azimuth_cdeg, 5953);  // atan2(1.7, 1.0) = 59.53 deg
  }
  EXPECT_EQ(r.of(belt::MsgType::kHeartbeat).size(), 5u);  // 0 .. 800 ms
}

TEST(ScenePlayer, LateCallsSendOnlyTheNewestFrameAndLoopingGoesOn) {
  testing::LinkRig r(no_config());
  ScenePlayer player(frames_at_15hz(3), {}, true);
  const Clock::time_point start{std::chrono::seconds(100)};
  ASSERT_TRUE(player.step(*r.link, start));
  // 500 ms late: 0.2 s a pass, so the frames of passes 0..2 came due; only the newest goes.
  ASSERT_TRUE(player.step(*r.link, start + milliseconds(500)));
  EXPECT_EQ(player.frames_offered(), 8u);
  const auto scenes = r.of(belt::MsgType::kScene);
  ASSERT_EQ(scenes.size(), 2u);
  EXPECT_EQ(scenes[1]->at, start + milliseconds(500));  // never a time point in the past
  EXPECT_EQ(scenes[1]->message.scene.age_ms, 33);       // the frame due at 466.7 ms
  EXPECT_EQ(r.link->counters().scenes_replaced, 6u);
  const Clock::duration pass = std::chrono::nanoseconds(199'999'999);  // 3 frames at 15 Hz
  EXPECT_EQ(player.next_wakeup(*r.link, start + milliseconds(500)),
            start + 2 * pass + std::chrono::nanoseconds(133'333'333));
}

}  // namespace
}  // namespace sov::belt_output
