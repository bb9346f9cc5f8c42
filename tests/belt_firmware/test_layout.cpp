#include <gtest/gtest.h>

#include "sov/belt_fw/layout.hpp"

namespace sov::belt::fw {
namespace {

TEST(BeltLayout, ActuatorAzimuthsWrapIntoRange) {
  const ActuatorLayout l{8, 0, 4500, true};
  EXPECT_EQ(actuator_azimuth_cdeg(l, 0), 0);
  EXPECT_EQ(actuator_azimuth_cdeg(l, 2), 9000);
  EXPECT_EQ(actuator_azimuth_cdeg(l, 4), 18000);
  EXPECT_EQ(actuator_azimuth_cdeg(l, 5), -13500);
  EXPECT_TRUE(is_ring(l));
  EXPECT_FALSE(is_ring(ActuatorLayout{5, -9000, 4500, true}));
  EXPECT_TRUE(valid(l));
  EXPECT_FALSE(valid(ActuatorLayout{0, 0, 4500, true}));
  EXPECT_FALSE(valid(ActuatorLayout{33, 0, 4500, true}));
}

TEST(BeltLayout, AzimuthBetweenTwoActuatorsIsPannedLinearly) {
  const ActuatorLayout l{8, 0, 4500, true};
  const Placement p = place(l, 6000);  // +60 deg: between 45 (index 1) and 90 (index 2), nearer 45
  ASSERT_EQ(p.n, 2);
  EXPECT_EQ(p.index[0], 1);
  EXPECT_EQ(p.index[1], 2);
  EXPECT_EQ(p.weight[1], 1500 * 256 / 4500);
  EXPECT_EQ(p.weight[0] + p.weight[1], Placement::kWeightOne);
  const Placement left = place(l, -6000);  // -60 deg: -45 (index 7) and -90 (index 6)
  ASSERT_EQ(left.n, 2);
  EXPECT_EQ(left.index[0], 7);
  EXPECT_EQ(left.index[1], 6);
  EXPECT_EQ(left.weight[1], p.weight[1]);
}

TEST(BeltLayout, ExactHitNearestOnlyAndArcEnds) {
  const ActuatorLayout ring{8, 0, 4500, true};
  EXPECT_EQ(place(ring, 9000).n, 1);
  EXPECT_EQ(place(ring, 9000).index[0], 2);
  // Across the ring's seam: 170 deg lies between 135 (index 3) and 180 (index 4); -170 between 180 and -135.
  EXPECT_EQ(place(ring, -17000).index[0], 4);
  EXPECT_EQ(place(ring, -17000).index[1], 5);

  const ActuatorLayout arc{5, -9000, 4500, true};  // -90 .. +90 in front only
  const Placement behind = place(arc, 17000);
  ASSERT_EQ(behind.n, 1);
  EXPECT_EQ(behind.index[0], 4);  // the right-hand end takes it all
  const ActuatorLayout nearest{8, 0, 4500, false};
  EXPECT_EQ(place(nearest, 6000).n, 1);
  EXPECT_EQ(place(nearest, 6000).index[0], 1);
}

TEST(BeltLayout, ThreeActuatorRingSplitsHalfWayBetweenNeighbours) {
  const ActuatorLayout l{3, 0, 12000, true};  // 0, 120, -120
  const Placement p = place(l, 18000);        // between 120 (index 1) and -120 (index 2)
  ASSERT_EQ(p.n, 2);
  EXPECT_EQ(p.weight[0], 128);
  EXPECT_EQ(place(ActuatorLayout{1, 0, 0, true}, 9000).n, 1);
}

}  // namespace
}  // namespace sov::belt::fw
