// The classes object_from_points gives (object_properties.h) on constructed segmentation sets: a
// narrow wall cut by the VOI's boundary or the image's side is a wall, while a strip as narrow in
// mid-view, a box at the VOI's end, a moving surface and a trunk with its stereo halo are not.
// The head-height class through the whole obstacle segmentation (obstacles.h): a sign over a crate
// and a sign seen over the crate behind it are head-height objects of their own, a cabinet seen
// over a box before it is not.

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

TEST(HeadHeightObjects, ACrateJustBehindASignHoldsNothingUp) {
  // A crate 0.2 m behind the sign, its top seen just under the sign's lower edge in the image: the
  // crate's top is within 0.1 m of the lowest points of the sign's cells (the sparse stereo halo
  // under the sign's edge), but it reaches nowhere near their top: it holds nothing up.
  SyntheticScene scene;
  scene.add({-0.5f, 0.5f, 1.3f, 1.7f, 3.0f});      // the sign
  scene.add({-0.5f, 0.5f, 1.2f, 1.29f, 3.0f}, 7);  // the halo under its lower edge
  scene.add({-0.4f, 0.4f, 0.0f, 1.12f, 3.2f});     // the crate behind it
  const auto found = hanging_and_standing(scene);
  ASSERT_TRUE(found.has_value());
  const auto& [sign, crate] = *found;
  EXPECT_NEAR(sign.center[2], 3.0, 0.02);
  EXPECT_NEAR(sign.size[0], 1.0, 0.05);
  EXPECT_NEAR(crate.center[2], 3.2, 0.02);
}

TEST(HeadHeightObjects, ACabinetSeenOverABoxBeforeItStands) {
  // The cabinet's upper part over the box is seen with a surface as near under it (the box), but
  // the cabinet is seen down to the ground beside the box, and its cells over the box are held up
  // from there, one beside the other: one standing object, no head-height piece.
  SyntheticScene scene;
  scene.add({-0.6f, 0.6f, 0.0f, 1.9f, 3.6f});   // the cabinet
  scene.add({-0.3f, 0.3f, 0.0f, 1.05f, 3.3f});  // the box before it
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_FALSE(objects.empty());
  for (const auto& o : objects) EXPECT_FALSE(o.head_height);
  const auto cabinet = std::max_element(objects.begin(), objects.end(), [](const auto& a, const auto& b) {
    return a.size[0] * a.size[1] < b.size[0] * b.size[1];
  });
  EXPECT_NEAR(cabinet->size[0], 1.2, 0.06);
  EXPECT_NEAR(cabinet->size[1], 1.75, 0.06);
}

TEST(HeadHeightObjects, APersonSeenOverACrateJustBeforeThemIsNotDropped) {
  // Only the person's upper body is seen, over the crate just before them that hides the rest,
  // and the crate reaches nowhere near its top; but it moves, and nothing hangs in the air and
  // moves: its cells stay in the standing layer (with the crate, a merged cluster), not a hanging
  // piece dropped as the noise of re-created points.
  SyntheticScene scene;
  scene.add({-0.25f, 0.25f, 0.0f, 1.75f, 3.15f, true});  // the person
  scene.add({-0.4f, 0.4f, 0.0f, 1.0f, 3.0f});            // the crate before them
  scene.occlude();
  const auto objects = objects_of(scene);
  const auto tallest = std::max_element(objects.begin(), objects.end(),
                                        [](const auto& a, const auto& b) { return a.size[1] < b.size[1]; });
  ASSERT_NE(tallest, objects.end());
  EXPECT_FALSE(tallest->head_height);
  EXPECT_NEAR(tallest->center[1] - 0.5 * tallest->size[1], SyntheticScene::kCameraHeightM - 1.75, 0.05);
}

}  // namespace
}  // namespace sov::segmentation
