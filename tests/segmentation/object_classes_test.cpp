// The classes object_from_points gives (object_properties.h) on constructed segmentation sets: a
// narrow wall cut by the VOI's boundary or the image's side is a wall, while a strip as narrow in
// mid-view, a box at the VOI's end, a moving surface and a trunk with its stereo halo are not.
// The head-height class through the whole obstacle segmentation (obstacles.h): a sign over a crate
// is a head-height object of its own.

#include "object_properties.h"

#include <algorithm>
#include <optional>
#include <utility>

#include <gtest/gtest.h>

#include "obstacles.h"
#include "synthetic_scene.h"
#include "u_disparity.h"

namespace sov::segmentation {
namespace {

using testing::FrontBox;
using testing::SyntheticScene;

/// The class of the object of all the scene's obstacle points (as one region), judged with the
/// VOI `voi` (none: only the image's sides cut a wall).
scene::ObjectClass class_of(SyntheticScene& scene, const ObstacleConfig& config, const SceneVolume* voi) {
  const FrameContext ctx = scene.context();
  const std::vector<std::uint8_t> selected = select_obstacle_points(ctx, config, SceneVolume{});
  std::vector<int> members;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    if (selected[i] != 0) members.push_back(static_cast<int>(i));
  }
  std::vector<float> scratch;
  return object_from_points(ctx, members, config, scratch, voi).object_class;
}

TEST(ObjectClasses, ANarrowWallStripAtTheVoisSideIsAWall) {
  // The wall beside the path 2.4 m to the side, in the VOI only 4.0-4.9 m ahead: 0.9 m of it,
  // under wall_min_width_m, but it goes on out of the VOI's side.
  SyntheticScene scene;
  scene.add_side_wall(-2.4f, 4.0f, 4.9f, 0.0f, 2.2f);
  const SceneVolume voi;
  EXPECT_EQ(class_of(scene, ObstacleConfig{}, &voi), scene::ObjectClass::kWall);
  // Without the VOI nothing cuts it (its pixels are far from the image's sides).
  EXPECT_EQ(class_of(scene, ObstacleConfig{}, nullptr), scene::ObjectClass::kObstacle);
}

TEST(ObjectClasses, AsNarrowAStripInMidViewIsAnObstacle) {
  // 0.9 m of a tall flat surface 1.5 m to the side, 3.7-4.6 m ahead: nothing cuts it, it may be a
  // panel or a door seen whole.
  SyntheticScene scene;
  scene.add_side_wall(-1.5f, 3.7f, 4.6f, 0.0f, 2.2f);
  const SceneVolume voi;
  EXPECT_EQ(class_of(scene, ObstacleConfig{}, &voi), scene::ObjectClass::kObstacle);
}

TEST(ObjectClasses, ANarrowWallStripCutByTheImagesSideIsAWall) {
  // The wall beside the path 2 m to the right, seen from the image's right side (2.2 m ahead) to
  // 3.1 m ahead where something before it hides the rest; the same strip with its near end
  // hidden too is seen whole and is no wall.
  SyntheticScene scene;
  scene.add_side_wall(2.0f, 1.0f, 3.1f, 0.0f, 2.2f);
  EXPECT_EQ(class_of(scene, ObstacleConfig{}, nullptr), scene::ObjectClass::kWall);
  SyntheticScene whole;
  whole.add_side_wall(2.0f, 2.3f, 3.2f, 0.0f, 2.2f);
  EXPECT_EQ(class_of(whole, ObstacleConfig{}, nullptr), scene::ObjectClass::kObstacle);
}

TEST(ObjectClasses, ABoxFaceAtTheVoisEndIsNoWall) {
  // A box 0.9 m wide and 1.1 m tall at the VOI's far end: at its boundary, but no taller than a
  // box can be.
  SyntheticScene scene;
  scene.add({-0.5f, 0.4f, 0.0f, 1.1f, 4.85f});
  const SceneVolume voi;
  EXPECT_EQ(class_of(scene, ObstacleConfig{}, &voi), scene::ObjectClass::kObstacle);
}

TEST(ObjectClasses, AMovingSurfaceIsNoWall) {
  // The strip of the first test, moving (people crossing side by side at the VOI's side).
  SyntheticScene scene;
  scene.add_side_wall(-2.4f, 4.0f, 4.9f, 0.0f, 2.2f);
  for (auto& p : scene.points()) p.dynamic = true;
  const SceneVolume voi;
  EXPECT_EQ(class_of(scene, ObstacleConfig{}, &voi), scene::ObjectClass::kObstacle);
}

TEST(ObjectClasses, ATrunkWithItsSparseHaloAtTheVoisSideIsNoWall) {
  // A trunk 0.25 m wide at the VOI's side, 4 m ahead, and beside it the halo of stereo fattening
  // at its depth: one flat, tall plane 0.85 m wide, but only the trunk's slices are solid.
  SyntheticScene scene;
  scene.add({2.2f, 2.45f, 0.0f, 2.2f, 4.0f});    // the trunk
  scene.add({1.6f, 2.2f, 0.0f, 2.2f, 4.0f}, 6);  // its halo: every 6th block
  const SceneVolume voi;
  EXPECT_EQ(class_of(scene, ObstacleConfig{}, &voi), scene::ObjectClass::kObstacle);
  // Counting the halo's slices as solid, it would be a wall.
  ObstacleConfig any_slice;
  any_slice.wall_cut_min_slice_share = 0.0f;
  EXPECT_EQ(class_of(scene, any_slice, &voi), scene::ObjectClass::kWall);
}

/// The objects a fresh segmenter finds in the scene, left to right.
std::vector<scene::SceneObject> objects_of(SyntheticScene& scene) {
  FrameContext ctx = scene.context();
  ObstacleSegmenter seg(ObstacleConfig{}, SceneVolume{});
  IdAllocator ids;
  std::vector<scene::SceneObject> objects = seg.process(ctx, ids).objects;
  std::sort(objects.begin(), objects.end(),
            [](const auto& a, const auto& b) { return a.center[0] < b.center[0]; });
  return objects;
}

/// The objects of the scene (occluded) when they are a head-height one and one that is not, in
/// that order; none otherwise.
std::optional<std::pair<scene::SceneObject, scene::SceneObject>> hanging_and_standing(SyntheticScene& scene) {
  scene.occlude();
  const auto objects = objects_of(scene);
  if (objects.size() != 2 || objects[0].head_height == objects[1].head_height) return std::nullopt;
  return objects[0].head_height ? std::pair{objects[0], objects[1]} : std::pair{objects[1], objects[0]};
}

TEST(HeadHeightObjects, ASignOverACrateIsAHeadHeightObjectOfItsOwn) {
  // 0.2 m of free air between the crate's top and the sign's lower edge, the sign 0.2 m before
  // the crate's face: both under the merge gap 2.8 m ahead (0.27 m), but the sign does not sit
  // on the crate; a cane passes under the sign, not the crate.
  SyntheticScene scene;
  scene.add({-0.4f, 0.4f, 0.0f, 1.0f, 3.0f});  // the crate
  scene.add({-0.5f, 0.5f, 1.2f, 1.6f, 2.8f});  // the sign over it
  const auto found = hanging_and_standing(scene);
  ASSERT_TRUE(found.has_value());
  const auto& [sign, crate] = *found;
  EXPECT_NEAR(sign.size[0], 1.0, 0.05);
  EXPECT_NEAR(sign.center[1], SyntheticScene::kCameraHeightM - 1.4, 0.05);
  EXPECT_NEAR(crate.size[1], 0.85, 0.05);
}

}  // namespace
}  // namespace sov::segmentation
