#include <gtest/gtest.h>

#include <limits>

#include "sov/belt_output/urgency.h"

namespace sov::belt_output {
namespace {

using scene::ObjectClass;

TEST(Urgency, FallsWithDistanceFromNearToFar) {
  const UrgencyConfig c;
  EXPECT_DOUBLE_EQ(urgency({0.3, std::nullopt, ObjectClass::kNegative, false}, c), 1.0);
  EXPECT_DOUBLE_EQ(urgency({c.far_m + 1, std::nullopt, ObjectClass::kNegative, false}, c), 0.0);
  const double at2 = urgency({2.0, std::nullopt, ObjectClass::kObstacle, false}, c);
  const double at4 = urgency({4.0, std::nullopt, ObjectClass::kObstacle, false}, c);
  EXPECT_GT(at2, at4);
  EXPECT_GT(at4, 0.0);
}

TEST(Urgency, HolesAndHeadHeightRankAboveObstaclesAboveWalls) {
  const UrgencyConfig c;
  const double hole = urgency({2.0, std::nullopt, ObjectClass::kNegative, false}, c);
  const double head = urgency({2.0, std::nullopt, ObjectClass::kObstacle, true}, c);
  const double obstacle = urgency({2.0, std::nullopt, ObjectClass::kObstacle, false}, c);
  const double wall = urgency({2.0, std::nullopt, ObjectClass::kWall, false}, c);
  EXPECT_DOUBLE_EQ(hole, head);
  EXPECT_GT(head, obstacle);
  EXPECT_GT(obstacle, wall);
}

TEST(Urgency, ClosingSpeedRaisesAFarObject) {
  const UrgencyConfig c;
  const double still = urgency({4.5, std::nullopt, ObjectClass::kObstacle, false}, c);
  const double receding = urgency({4.5, -2.0, ObjectClass::kObstacle, false}, c);
  const double closing = urgency({4.5, 4.5, ObjectClass::kObstacle, false}, c);  // contact in 1 s
  EXPECT_DOUBLE_EQ(receding, still);
  EXPECT_DOUBLE_EQ(closing, c.weight_obstacle);
  EXPECT_GT(closing, still);
}

TEST(Urgency, TimeToContactOnlyWhenClosing) {
  EXPECT_FALSE(time_to_contact_s(3.0, std::nullopt));
  EXPECT_FALSE(time_to_contact_s(3.0, 0.0));
  EXPECT_FALSE(time_to_contact_s(3.0, -1.0));
  EXPECT_DOUBLE_EQ(*time_to_contact_s(3.0, 1.5), 2.0);
  EXPECT_DOUBLE_EQ(
      urgency({std::numeric_limits<double>::quiet_NaN(), std::nullopt, ObjectClass::kObstacle, false},
              UrgencyConfig{}),
      0.0);
}

}  // namespace
}  // namespace sov::belt_output
