#include <gtest/gtest.h>

#include <thread>

#include "sov/belt_link/fake_transport.h"
#include "sov/belt_output/link_runner.h"

namespace sov::belt_output {
namespace {

TEST(LinkRunner, SendsOfferedScenesFromItsThreadAndStopsWithAStoppingHeartbeat) {
  auto t = std::make_unique<belt_link::FakeTransport>();
  belt_link::FakeTransport* fake = t.get();
  LinkRunner runner(std::make_unique<BeltLink>(std::move(t)));
  belt::SceneFrame s;
  s.object_count = 1;
  runner.offer(s, Clock::now());
  // Waiting for an outcome, not timing it: the thread sends within a poll period or two.
  const Clock::time_point give_up = Clock::now() + std::chrono::seconds(5);
  while (runner.counters().scenes_sent == 0 && Clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(runner.counters().scenes_sent, 1u);
  EXPECT_NE(runner.status().find("scenes_sent=1"), std::string::npos) << runner.status();
  runner.stop();
  runner.stop();  // idempotent
  ASSERT_FALSE(fake->sent().empty());
  belt::Message last;
  ASSERT_TRUE(belt::decode(fake->sent().back(), last).ok());
  EXPECT_EQ(last.type, belt::MsgType::kHeartbeat);
  EXPECT_EQ(last.heartbeat.state, belt::HostState::kStopping);
  EXPECT_GE(runner.counters().heartbeats_sent, 2u);  // at link-up and at stop
}

}  // namespace
}  // namespace sov::belt_output
