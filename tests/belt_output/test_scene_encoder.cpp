#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "sov/belt/protocol.hpp"
#include "sov/belt_output/scene_encoder.h"

namespace sov::belt_output {
namespace {

/// An object at `azimuth_deg` (+ right), `distance_m` ahead-ish, at camera height.
scene::SceneObject object_at(int id, double azimuth_deg, double distance_m,
                             scene::ObjectClass c = scene::ObjectClass::kObstacle) {
  scene::SceneObject o;
  o.id = id;
  o.object_class = c;
  const double a = azimuth_deg * std::numbers::pi / 180.0;
  o.center[0] = distance_m * std::sin(a);
  o.center[1] = 0;
  o.center[2] = distance_m * std::cos(a);
  o.size[0] = 0.4;
  o.size[1] = 1.2;
  o.size[2] = 0.4;
  o.distance_m = distance_m;
  o.azimuth_deg = azimuth_deg;
  return o;
}

scene::SceneFrame frame_with(std::vector<scene::SceneObject> objects, TimestampNs t = 1'000'000'000) {
  scene::SceneFrame f;
  f.t = t;
  f.objects = std::move(objects);
  f.free_space = scene::FreeSpace{-10.0, 4.0, 1.2};
  return f;
}

TEST(SceneEncoder, AzimuthIsPositiveToTheRightAsOnTheBelt) {
  SceneEncoder enc;
  const belt::SceneFrame b = enc.encode(frame_with({object_at(1, 60, 2.0), object_at(2, -60, 2.5)}));
  ASSERT_EQ(b.object_count, 2);
  // The nearer one first (same class); +60 deg (x > 0, the wearer's right) is +6000 cdeg.
  EXPECT_EQ(b.objects[0].id, 1);
  EXPECT_EQ(b.objects[0].azimuth_cdeg, 6000);
  EXPECT_EQ(b.objects[1].azimuth_cdeg, -6000);
  EXPECT_EQ(b.objects[0].distance_mm, 2000);
  EXPECT_EQ(b.objects[0].width_mm, 400);
  EXPECT_EQ(b.objects[0].height_mm, 1200);
}

TEST(SceneEncoder, ElevationIsPositiveUpAgainstCameraY) {
  scene::SceneObject up = object_at(1, 0, 2.0);
  up.center[1] = -2.0;  // y down in the camera frame: 45 deg above the horizontal
  scene::SceneObject down = object_at(2, 0, 2.0);
  down.center[1] = 2.0;
  SceneEncoder enc;
  const belt::SceneFrame b = enc.encode(frame_with({up, down}));
  ASSERT_EQ(b.object_count, 2);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(b.objects[i].elevation_cdeg, b.objects[i].id == 1 ? 4500 : -4500);
  }
}

TEST(SceneEncoder, ClassesAndFlags) {
  scene::SceneObject hole = object_at(1, 0, 2.0, scene::ObjectClass::kNegative);
  scene::SceneObject wall = object_at(2, 40, 2.0, scene::ObjectClass::kWall);
  scene::SceneObject branch = object_at(3, -5, 2.0);
  branch.head_height = true;
  scene::SceneObject person = object_at(4, 30, 3.0);
  person.dynamic = true;
  SceneEncoder enc;
  const belt::SceneFrame b = enc.encode(frame_with({hole, wall, branch, person}));
  ASSERT_EQ(b.object_count, 4);
  for (std::size_t i = 0; i < b.object_count; ++i) {
    const belt::SceneObject& o = b.objects[i];
    switch (o.id) {
      case 1:
        EXPECT_EQ(o.cls, belt::ObjectClass::kHole);
        EXPECT_EQ(o.flags, belt::kObjNegative);
        break;
      case 2:
        EXPECT_EQ(o.cls, belt::ObjectClass::kWall);
        EXPECT_EQ(o.flags, 0);
        break;
      case 3:
        EXPECT_EQ(o.cls, belt::ObjectClass::kObstacle);
        EXPECT_EQ(o.flags, belt::kObjHeadHeight);
        break;
      case 4: EXPECT_EQ(o.flags, belt::kObjDynamic); break;
      default: ADD_FAILURE() << "id " << o.id;
    }
  }
  // Hazards first: the hole and the head-height branch (same urgency, id order), then the rest.
  EXPECT_EQ(b.objects[0].id, 1);
  EXPECT_EQ(b.objects[1].id, 3);
  EXPECT_GT(b.objects[1].urgency, b.objects[2].urgency);
}

TEST(SceneEncoder, AlertsFromHazardsInThePathOnly) {
  SceneEncoder enc;
  scene::SceneObject hole_ahead = object_at(1, 0, 2.0, scene::ObjectClass::kNegative);
  scene::SceneObject hole_aside = object_at(2, 60, 2.0, scene::ObjectClass::kNegative);
  scene::SceneObject far_branch = object_at(3, 0, 4.5);
  far_branch.head_height = true;
  belt::SceneFrame b = enc.encode(frame_with({hole_aside, far_branch}));
  EXPECT_EQ(b.alerts, 0);
  b = enc.encode(frame_with({hole_ahead}, 2'000'000'000));
  EXPECT_EQ(b.alerts, belt::kAlertDropAhead);
  scene::SceneObject branch = far_branch;
  branch.distance_m = 1.5;
  branch.center[2] = 1.5;
  b = enc.encode(frame_with({branch}, 3'000'000'000));
  EXPECT_EQ(b.alerts, belt::kAlertHeadHeight);
}

TEST(SceneEncoder, PathBlockedAndSensorDegraded) {
  SceneEncoder enc;
  scene::SceneFrame f = frame_with({});
  f.free_space.reset();
  f.health = Health::kDegraded;
  belt::SceneFrame b = enc.encode(f);
  EXPECT_EQ(b.alerts, belt::kAlertPathBlocked | belt::kAlertSensorDegraded);
  EXPECT_EQ(b.free_distance_mm, 0);
  f.free_space = scene::FreeSpace{-10.0, 4.0, 1.2};
  f.health = Health::kOk;
  b = enc.encode(f);
  EXPECT_EQ(b.alerts, 0);
  EXPECT_EQ(b.free_azimuth_cdeg, -1000);
  EXPECT_EQ(b.free_distance_mm, 4000);
  f.free_space->depth_m = 0.6;
  EXPECT_EQ(enc.encode(f).alerts, belt::kAlertPathBlocked);
}

TEST(SceneEncoder, ConfidenceFollowsFrameHealth) {
  SceneEncoder enc;
  scene::SceneFrame f = frame_with({object_at(1, 0, 2.0)});
  EXPECT_EQ(enc.encode(f).objects[0].confidence, 255);
  f.health = Health::kFault;
  EXPECT_LT(enc.encode(f).objects[0].confidence, 128);
}

scene::SceneObject moving_at(int id, double azimuth_deg, double distance_m) {
  scene::SceneObject o = object_at(id, azimuth_deg, distance_m);
  o.dynamic = true;
  return o;
}

TEST(SceneEncoder, ClosingSpeedFromConsecutiveFramesGivesApproaching) {
  SceneEncoder enc;
  const TimestampNs dt = 66'666'667;  // 15 Hz
  belt::SceneFrame b = enc.encode(frame_with({moving_at(7, 0, 4.0), object_at(8, 5, 4.0)}, 1'000'000'000));
  EXPECT_EQ(b.alerts & belt::kAlertApproaching, 0);  // first sighting: speed unknown
  ASSERT_EQ(b.objects[0].id, 7);
  const std::uint8_t still_urgency = b.objects[0].urgency;
  // Both 2 m/s closer (the person walks, the wearer walks to the box): 4.0 -> 3.8667 m in one frame,
  // time to contact < 2 s; only the moving one is "approaching", both get more urgent.
  const double d1 = 4.0 - 2.0 * 0.0666667;
  b = enc.encode(frame_with({moving_at(7, 0, d1), object_at(8, 5, d1)}, 1'000'000'000 + dt));
  ASSERT_TRUE(enc.closing_speed_mps(7));
  EXPECT_NEAR(*enc.closing_speed_mps(7), 2.0, 1e-3);
  EXPECT_NEAR(*enc.closing_speed_mps(8), 2.0, 1e-3);
  EXPECT_EQ(b.alerts & belt::kAlertApproaching, belt::kAlertApproaching);
  EXPECT_GT(b.objects[0].urgency, still_urgency);
  EXPECT_GT(b.objects[1].urgency, still_urgency);
  b = enc.encode(frame_with({object_at(8, 5, d1 - 2.0 * 0.0666667)}, 1'000'000'000 + 2 * dt));
  EXPECT_EQ(b.alerts & belt::kAlertApproaching, 0);
  // After a gap longer than max_track_gap_s the old sighting is not used.
  b = enc.encode(frame_with({object_at(7, 0, 3.0)}, 3'000'000'000));
  EXPECT_FALSE(enc.closing_speed_mps(7));
}

TEST(SceneEncoder, AtMostMaxObjectsMostUrgentFirstAndAValidFrame) {
  std::vector<scene::SceneObject> many;
  for (int i = 0; i < 40; ++i) many.push_back(object_at(i + 1, -50.0 + 2.5 * i, 0.6 + 0.1 * i));
  many.push_back(object_at(100, 0, 4.8, scene::ObjectClass::kNegative));
  SceneEncoder enc;
  const belt::SceneFrame b = enc.encode(frame_with(many));
  ASSERT_EQ(b.object_count, belt::kMaxObjects);
  for (std::size_t i = 1; i < b.object_count; ++i) EXPECT_GE(b.objects[i - 1].urgency, b.objects[i].urgency);
  EXPECT_EQ(b.objects[0].id, 1);
  EXPECT_EQ(belt::validate(b), belt::Error::kOk);
  std::array<std::uint8_t, belt::kMaxMessageSizeV1> buf{};
  const auto n = belt::encode(5, b, buf);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(n.value, belt::scene_frame_size(belt::kMaxObjects));
  belt::Message m;
  ASSERT_TRUE(belt::decode(std::span<const std::uint8_t>(buf.data(), n.value), m).ok());
  EXPECT_EQ(m.scene, b);
}

TEST(SceneEncoder, OutOfRangeValuesAreClampedPerTheSpec) {
  scene::SceneObject o = object_at(70000, 0, 80.0);  // id beyond u16, distance beyond 65.534 m
  o.size[0] = std::numeric_limits<double>::quiet_NaN();
  o.size[1] = 100.0;
  o.center[2] = -1.0;  // behind
  o.center[0] = 0.0;
  SceneEncoder enc;
  const belt::SceneFrame b = enc.encode(frame_with({o}));
  ASSERT_EQ(b.object_count, 1);
  EXPECT_EQ(b.objects[0].id, 0xFFFF);
  EXPECT_EQ(b.objects[0].distance_mm, belt::kDistanceUnknown);
  EXPECT_EQ(b.objects[0].width_mm, 0);
  EXPECT_EQ(b.objects[0].height_mm, 65535);
  EXPECT_EQ(std::abs(b.objects[0].azimuth_cdeg), 18000);
  EXPECT_EQ(b.capture_time_us, 1'000'000u);
  EXPECT_EQ(belt::validate(b), belt::Error::kOk);
}

}  // namespace
}  // namespace sov::belt_output
