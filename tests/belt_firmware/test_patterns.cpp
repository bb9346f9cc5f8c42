#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "sov/belt_fw/patterns.hpp"

namespace sov::belt::fw {
namespace {

std::vector<bool> waveform(Pattern p, std::uint16_t period_ms = 0) {
  std::vector<bool> on;
  const ActuatorState s{200, p, period_ms};
  for (std::uint32_t t = 0; t < 4200; t += 10) on.push_back(drive_level(s, 0, 8, t) != 0);
  return on;
}

TEST(BeltPatterns, AlertAndCueRhythmsAreDistinct) {
  const Pattern all[] = {Pattern::kFreeDirection, Pattern::kDropAhead,   Pattern::kHeadHeight,
                         Pattern::kApproaching,   Pattern::kPathBlocked, Pattern::kLinkLost,
                         Pattern::kSteady};
  std::set<std::vector<bool>> seen;
  for (const Pattern p : all) {
    const std::vector<bool> w = waveform(p);
    EXPECT_TRUE(seen.insert(w).second) << to_string(p) << " repeats another pattern";
    EXPECT_NE(std::count(w.begin(), w.end(), true), 0) << to_string(p) << " never vibrates";
  }
  // No object pulse rate (120 .. 1000 ms) imitates an alert.
  for (std::uint16_t period = 120; period <= 1000; period += 20) {
    EXPECT_EQ(seen.count(waveform(Pattern::kPulse, period)), 0u) << period;
  }
}

TEST(BeltPatterns, PulseIsOnHalfItsPeriodAtTheStatedIntensity) {
  const ActuatorState s{123, Pattern::kPulse, 200};
  EXPECT_EQ(drive_level(s, 0, 1, 0), 123);
  EXPECT_EQ(drive_level(s, 0, 1, 99), 123);
  EXPECT_EQ(drive_level(s, 0, 1, 100), 0);
  EXPECT_EQ(drive_level(s, 0, 1, 399), 0);
  EXPECT_EQ(drive_level(ActuatorState{}, 0, 1, 0), 0);
}

TEST(BeltPatterns, LinkLostSweepsOneActuatorAtATime) {
  const ActuatorState s{160, Pattern::kLinkLost, 0};
  for (std::uint32_t t = 0; t < 2000; t += 7) {
    int on = 0;
    for (std::uint8_t i = 0; i < 8; ++i) on += drive_level(s, i, 8, t) != 0 ? 1 : 0;
    EXPECT_EQ(on, 1) << t;
  }
  EXPECT_NE(drive_level(s, 0, 8, 0), 0);
  EXPECT_NE(drive_level(s, 1, 8, 60), 0);
}

TEST(BeltPatterns, NamesAreUnique) {
  std::set<std::string> names;
  for (std::uint8_t p = 0; p <= kPatternMax; ++p) names.insert(to_string(static_cast<Pattern>(p)));
  EXPECT_EQ(names.size(), kPatternMax + 1u);
}

}  // namespace
}  // namespace sov::belt::fw
