#include <gtest/gtest.h>

#include "sov/belt_fw/renderer.hpp"
#include "wire.hpp"

namespace sov::belt::fw {
namespace {

using test::one_object;

const ActuatorLayout kRing8{8, 0, 4500, true};  // 0 ahead, 2 right (+90), 6 left (-90)

ActuatorFrame rendered(const SceneFrame& s, const Config& cfg = {}, const ActuatorLayout& l = kRing8,
                       bool fresh = true) {
  ActuatorFrame f;
  render_scene(s, fresh, cfg, l, f);
  return f;
}

int side_sum(const ActuatorFrame& f, const ActuatorLayout& l, int sign) {
  int sum = 0;
  for (std::uint8_t i = 0; i < f.count; ++i) {
    const int az = actuator_azimuth_cdeg(l, i);
    if (az * sign > 0 && az != 18000) sum += f.motor[i].intensity;
  }
  return sum;
}

TEST(BeltRenderer, ObjectOnTheRightDrivesRightMotorsAndOnTheLeftLeftMotors) {
  const ActuatorFrame right = rendered(one_object(6000, 1500));
  EXPECT_GT(side_sum(right, kRing8, +1), 0);
  EXPECT_EQ(side_sum(right, kRing8, -1), 0);
  EXPECT_EQ(right.motor[1].pattern, Pattern::kPulse);  // 45 deg, the nearer neighbour: stronger
  EXPECT_GT(right.motor[1].intensity, right.motor[2].intensity);
  EXPECT_GT(right.motor[2].intensity, 0);

  const ActuatorFrame left = rendered(one_object(-6000, 1500));
  EXPECT_GT(side_sum(left, kRing8, -1), 0);
  EXPECT_EQ(side_sum(left, kRing8, +1), 0);
  EXPECT_EQ(left.motor[7].intensity, right.motor[1].intensity);  // mirror image
  EXPECT_EQ(left.motor[6].intensity, right.motor[2].intensity);

  // Same on a 16-actuator belt starting behind the wearer.
  const ActuatorLayout ring16{16, -18000, 2250, true};
  EXPECT_GT(side_sum(rendered(one_object(6000, 1500), {}, ring16), ring16, +1), 0);
  EXPECT_EQ(side_sum(rendered(one_object(6000, 1500), {}, ring16), ring16, -1), 0);
}

TEST(BeltRenderer, TheWorkedExampleOfTheSpec) {
  // docs/belt-protocol.md 10.5: +60 deg at 1.5 m on the default ring. s = 255 * 3500 / 4500 = 198,
  // weights 171 / 85 of 256, period 120 + 880 * 1000 / 4500 = 315 ms.
  const ActuatorFrame f = rendered(one_object(6000, 1500));
  EXPECT_EQ(f.motor[1], (ActuatorState{132, Pattern::kPulse, 315}));
  EXPECT_EQ(f.motor[2], (ActuatorState{65, Pattern::kPulse, 315}));
  EXPECT_EQ(f.active(), 2);
}

TEST(BeltRenderer, NearerIsStrongerAndFaster) {
  std::uint8_t last_level = 0;
  std::uint16_t last_period = 0xFFFF;
  for (const std::uint16_t d : {4500, 3500, 2500, 1500, 800}) {
    const ActuatorFrame f = rendered(one_object(9000, d));  // on actuator 2 exactly
    EXPECT_GT(f.motor[2].intensity, last_level) << d;
    EXPECT_LT(f.motor[2].period_ms, last_period) << d;
    last_level = f.motor[2].intensity;
    last_period = f.motor[2].period_ms;
  }
  EXPECT_EQ(rendered(one_object(9000, 300)).motor[2].intensity, 255);
  EXPECT_EQ(rendered(one_object(9000, 300)).motor[2].period_ms, kPulseNearMs);
  EXPECT_EQ(rendered(one_object(9000, 6000)).active(), 0);              // beyond kFarMm
  EXPECT_EQ(rendered(one_object(9000, kDistanceUnknown)).active(), 0);  // unknown, not urgent
  EXPECT_EQ(rendered(one_object(9000, kDistanceUnknown, 200)).motor[2].intensity, 200);  // urgency shows it
}

TEST(BeltRenderer, AtMostMaxActiveAndUrgencyWinsTheMotors) {
  SceneFrame s;
  s.mode = Mode::kWalk;
  s.object_count = 8;
  for (std::uint8_t i = 0; i < 8; ++i) {
    s.objects[i].azimuth_cdeg = static_cast<std::int16_t>(actuator_azimuth_cdeg(kRing8, i));
    s.objects[i].distance_mm = 3000;
  }
  s.objects[5].urgency = 250;  // the least near would lose without its urgency
  s.objects[5].distance_mm = 4000;
  Config cfg;
  cfg.max_active = 3;
  const ActuatorFrame f = rendered(s, cfg);
  EXPECT_EQ(f.active(), 3);
  EXPECT_NE(f.motor[5].pattern, Pattern::kOff);
  cfg.max_active = 1;
  EXPECT_EQ(rendered(s, cfg).active(), 1);
  EXPECT_NE(rendered(s, cfg).motor[5].pattern, Pattern::kOff);
}

TEST(BeltRenderer, AlertsPlayTheirOwnPatternsInFrontAndComeFirst) {
  Config cfg;
  cfg.max_active = 3;
  const std::pair<std::uint8_t, Pattern> alerts[] = {{kAlertDropAhead, Pattern::kDropAhead},
                                                     {kAlertHeadHeight, Pattern::kHeadHeight},
                                                     {kAlertApproaching, Pattern::kApproaching},
                                                     {kAlertPathBlocked, Pattern::kPathBlocked}};
  for (const auto& [bit, pattern] : alerts) {
    SceneFrame s = one_object(9000, 1000);
    s.alerts = bit;
    const ActuatorFrame f = rendered(s, cfg);
    EXPECT_EQ(f.motor[0].pattern, pattern) << to_string(pattern);  // straight ahead
    EXPECT_EQ(f.motor[0].intensity, 255);
    EXPECT_EQ(f.motor[1].pattern, pattern);  // +45
    EXPECT_EQ(f.motor[7].pattern, pattern);  // -45
    EXPECT_EQ(f.motor[2].pattern, Pattern::kOff) << "the alerts took all 3 motors";
  }
  SceneFrame both = one_object(9000, 1000);
  both.alerts = kAlertApproaching | kAlertDropAhead;
  EXPECT_EQ(rendered(both, cfg).motor[0].pattern, Pattern::kDropAhead);

  // Alerts stay when the objects are stale, and in AlertsOnly.
  SceneFrame stale = one_object(9000, 1000);
  stale.alerts = kAlertHeadHeight;
  const ActuatorFrame f = rendered(stale, Config{}, kRing8, false);
  EXPECT_EQ(f.motor[0].pattern, Pattern::kHeadHeight);
  EXPECT_EQ(f.motor[2].pattern, Pattern::kOff);
  Config alerts_only;
  alerts_only.pattern_set = PatternSet::kAlertsOnly;
  EXPECT_EQ(rendered(stale, alerts_only).motor[2].pattern, Pattern::kOff);
  EXPECT_EQ(rendered(stale, alerts_only).motor[0].pattern, Pattern::kHeadHeight);
}

TEST(BeltRenderer, HazardObjectsUseTheAlertPatternWhereTheyAre) {
  SceneFrame s = one_object(-9000, 1500);
  s.objects[0].flags = kObjNegative;
  EXPECT_EQ(rendered(s).motor[6].pattern, Pattern::kDropAhead);
  s.objects[0].flags = kObjHeadHeight;
  EXPECT_EQ(rendered(s).motor[6].pattern, Pattern::kHeadHeight);
}

TEST(BeltRenderer, ConfigIntensityLimitsAndPatternSets) {
  Config cfg;
  cfg.intensity_max = 100;
  EXPECT_EQ(rendered(one_object(9000, 300), cfg).motor[2].intensity, 100);
  cfg.intensity_min = 90;
  EXPECT_EQ(rendered(one_object(9000, 4000), cfg).active(), 0);  // strength 56 is below the floor

  Config cont;
  cont.pattern_set = PatternSet::kContinuous;
  EXPECT_EQ(rendered(one_object(9000, 1000), cont).motor[2].pattern, Pattern::kSteady);
  EXPECT_EQ(rendered(one_object(9000, 1000), cont).motor[2].period_ms, 0);

  Config sparse;
  sparse.pattern_set = PatternSet::kSparse;
  SceneFrame two = one_object(6000, 1000);
  two.object_count = 2;
  two.objects[1] = two.objects[0];
  two.objects[1].azimuth_cdeg = -9000;
  two.objects[1].distance_mm = 2000;
  const ActuatorFrame f = rendered(two, sparse);
  EXPECT_EQ(f.active(), 1);  // one object, on its nearest actuator
  EXPECT_EQ(f.motor[1].pattern, Pattern::kPulse);
}

TEST(BeltRenderer, FreeDirectionIsAGentleCueOnlyInDirectionalAndSparse) {
  SceneFrame s;
  s.mode = Mode::kWalk;
  s.free_azimuth_cdeg = -4000;
  s.free_distance_mm = 4000;
  const ActuatorFrame f = rendered(s);
  EXPECT_EQ(f.active(), 1);
  EXPECT_EQ(f.motor[7].pattern, Pattern::kFreeDirection);
  EXPECT_EQ(f.motor[7].intensity, kFreeDirectionLevel);
  Config cont;
  cont.pattern_set = PatternSet::kContinuous;
  EXPECT_EQ(rendered(s, cont).active(), 0);
  s.free_distance_mm = 0;
  EXPECT_EQ(rendered(s).active(), 0);
}

TEST(BeltRenderer, StandbyAndDegradedSensing) {
  SceneFrame s = one_object(9000, 1000);
  const std::uint8_t full = rendered(s).motor[2].intensity;
  s.alerts = kAlertSensorDegraded;
  EXPECT_EQ(rendered(s).motor[2].intensity, full / 2);
  s.alerts = 0;
  s.mode = Mode::kStandby;
  EXPECT_EQ(rendered(s).active(), 0);
}

TEST(BeltRenderer, LinkLostCueUsesEveryActuatorWithinTheCap) {
  Config cfg;
  cfg.intensity_max = 120;
  ActuatorFrame f;
  render_link_lost(cfg, kRing8, f);
  for (std::uint8_t i = 0; i < 8; ++i) {
    EXPECT_EQ(f.motor[i].pattern, Pattern::kLinkLost);
    EXPECT_EQ(f.motor[i].intensity, 120);
  }
  EXPECT_EQ(f.motor[8].pattern, Pattern::kOff);
}

}  // namespace
}  // namespace sov::belt::fw
