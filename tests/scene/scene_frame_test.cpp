#include <gtest/gtest.h>

#include "sov/scene/scene_frame.h"

namespace sov::scene {
namespace {

SceneFrame sample() {
  SceneFrame f;
  f.t = 1403715273262142976;
  f.frame = 17;
  f.ground = GroundPlane{{0.0, -0.97, 0.24}, 1.55, 1.55};
  SceneObject o;
  o.id = 4;
  o.object_class = ObjectClass::kWall;
  o.dynamic = true;
  o.bbox[0] = 10;
  o.bbox[1] = 20;
  o.bbox[2] = 300;
  o.bbox[3] = 400;
  o.center[0] = -1.25;
  o.center[2] = 3.5;
  o.size[0] = 0.4;
  o.distance_m = 3.72;
  o.azimuth_deg = -19.65;
  f.objects.push_back(o);
  f.free_space = FreeSpace{12.5, 4.8, 1.2};
  f.stages_ms = {{"rectify", 1.5}, {"disparity", 42.25}};
  f.health = Health::kDegraded;
  return f;
}

TEST(SceneFrame, JsonLineFollowsTheFormatsFieldOrderAndNames) {
  const std::string line = to_json_line(sample());
  EXPECT_EQ(line.find('\n'), std::string::npos);
  EXPECT_EQ(line.rfind(R"({"t":1403715273262142976,"frame":17,"ground":{"normal":[0.0,-0.97,0.24])", 0), 0u)
      << line;
  EXPECT_NE(line.find(R"("class":"wall")"), std::string::npos);
  EXPECT_NE(line.find(R"("stages_ms":{"rectify":1.5,"disparity":42.25})"), std::string::npos) << line;
  EXPECT_NE(line.find(R"("health":"degraded")"), std::string::npos);
}

TEST(SceneFrame, RoundTripsThroughJson) {
  const SceneFrame in = sample();
  auto out = parse_scene_frame(to_json_line(in));
  ASSERT_TRUE(out.ok()) << out.error().message;
  EXPECT_EQ(out->t, in.t);
  EXPECT_EQ(out->frame, 17);
  ASSERT_TRUE(out->ground.has_value());
  EXPECT_DOUBLE_EQ(out->ground->normal[1], -0.97);
  ASSERT_EQ(out->objects.size(), 1u);
  EXPECT_EQ(out->objects[0].object_class, ObjectClass::kWall);
  EXPECT_TRUE(out->objects[0].dynamic);
  EXPECT_DOUBLE_EQ(out->objects[0].bbox[3], 400);
  EXPECT_DOUBLE_EQ(out->objects[0].azimuth_deg, -19.65);
  ASSERT_TRUE(out->free_space.has_value());
  EXPECT_DOUBLE_EQ(out->free_space->width_m, 1.2);
  ASSERT_EQ(out->stages_ms.size(), 2u);
  EXPECT_EQ(out->stages_ms[1].first, "disparity");
  EXPECT_EQ(out->health, Health::kDegraded);
}

TEST(SceneFrame, NullGroundAndFreeSpaceStayNull) {
  SceneFrame f;
  f.t = 5;
  const std::string line = to_json_line(f);
  EXPECT_NE(line.find(R"("ground":null)"), std::string::npos);
  EXPECT_NE(line.find(R"("free_space":null)"), std::string::npos);
  auto back = parse_scene_frame(line);
  ASSERT_TRUE(back.ok());
  EXPECT_FALSE(back->ground.has_value());
  EXPECT_FALSE(back->free_space.has_value());
}

TEST(SceneFrame, BadLinesAreRejectedWithTheField) {
  EXPECT_FALSE(parse_scene_frame("not json").ok());
  EXPECT_FALSE(parse_scene_frame(R"({"frame": 1})").ok());
  auto r = parse_scene_frame(R"({"t": 1, "objects": [{"id": 1, "class": "tree"}]})");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("class"), std::string::npos);
}

TEST(SceneFrame, AzimuthIsPositiveToTheRight) {
  EXPECT_NEAR(azimuth_deg_of(1.0, 1.0), 45.0, 1e-12);
  EXPECT_NEAR(azimuth_deg_of(-1.0, 1.0), -45.0, 1e-12);
  EXPECT_NEAR(azimuth_deg_of(0.0, 3.0), 0.0, 1e-12);
}

}  // namespace
}  // namespace sov::scene
