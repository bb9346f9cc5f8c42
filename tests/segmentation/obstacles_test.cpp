// The obstacle segmentation on synthetic segmentation sets: separate boxes, the far cluster that
// merges and separates when near, a sign hanging from a pole, a wall, ids kept across frames.

#include "obstacles.h"

#include <algorithm>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "synthetic_scene.h"
#include "wall_planes.h"

namespace sov::segmentation {
namespace {

using testing::FrontBox;
using testing::SyntheticScene;

/// The objects sorted by their centre's x (left to right).
std::vector<scene::SceneObject> by_x(std::vector<scene::SceneObject> objects) {
  std::sort(objects.begin(), objects.end(),
            [](const auto& a, const auto& b) { return a.center[0] < b.center[0]; });
  return objects;
}

/// The objects a fresh segmenter finds in the scene, left to right.
std::vector<scene::SceneObject> objects_of(SyntheticScene& scene, const ObstacleConfig& config = {}) {
  FrameContext ctx = scene.context();
  ObstacleSegmenter seg(config, SceneVolume{});
  IdAllocator ids;
  return by_x(seg.process(ctx, ids).objects);
}

TEST(Obstacles, TwoBoxesAreTwoObjectsWithTheirCentresAndSizes) {
  SyntheticScene scene;
  scene.add({-1.2f, -0.6f, 0.0f, 1.0f, 3.0f});
  scene.add({0.6f, 1.2f, 0.0f, 0.8f, 3.5f});
  FrameContext ctx = scene.context();
  ObstacleSegmenter seg(ObstacleConfig{}, SceneVolume{});
  IdAllocator ids;
  const ObstacleResult r = seg.process(ctx, ids);
  ASSERT_EQ(r.objects.size(), 2u);
  const auto objects = by_x(r.objects);
  // Points up to 0.15 m above the ground are the ground's: the boxes start there.
  const double cy0 = SyntheticScene::kCameraHeightM - (0.15 + 1.0) / 2,
               cy1 = SyntheticScene::kCameraHeightM - (0.15 + 0.8) / 2;
  EXPECT_NEAR(objects[0].center[0], -0.9, 0.03);
  EXPECT_NEAR(objects[0].center[1], cy0, 0.03);
  EXPECT_NEAR(objects[0].center[2], 3.0, 1e-3);
  EXPECT_NEAR(objects[0].size[0], 0.6, 0.05);
  EXPECT_NEAR(objects[0].size[1], 0.85, 0.05);
  EXPECT_NEAR(objects[1].center[0], 0.9, 0.03);
  EXPECT_NEAR(objects[1].center[1], cy1, 0.03);
  EXPECT_NEAR(objects[1].center[2], 3.5, 1e-3);
  EXPECT_NEAR(objects[1].size[0], 0.6, 0.05);
  EXPECT_NEAR(objects[1].size[1], 0.65, 0.05);
  for (const auto& o : objects) {
    EXPECT_EQ(o.object_class, scene::ObjectClass::kObstacle);
    EXPECT_FALSE(o.head_height);
    EXPECT_FALSE(o.dynamic);
    EXPECT_NE(o.id, 0);
  }
  EXPECT_NE(objects[0].id, objects[1].id);
  EXPECT_NEAR(objects[0].distance_m, std::hypot(0.6, 3.0), 0.1);
  EXPECT_NEAR(objects[0].azimuth_deg, scene::azimuth_deg_of(objects[0].center[0], 3.0), 1e-9);
  // The image box: the pixels of the left box's points, each standing for its 2x2 block.
  EXPECT_NEAR(objects[0].bbox[0], 640 + 700 * -1.2 / 3.0, 2.5);
  EXPECT_NEAR(objects[0].bbox[2], 640 + 700 * -0.6 / 3.0, 2.5);
  EXPECT_NEAR(objects[0].bbox[1], 360 + 700 * (1.6 - 1.0) / 3.0, 2.5);
  EXPECT_NEAR(objects[0].bbox[3], 360 + 700 * (1.6 - 0.15) / 3.0, 2.5);
  // Every point of a box carries its object's id, ground points none.
  for (std::size_t i = 0; i < r.point_object.size(); ++i) {
    if (ctx.height[i] <= 0.15f) {
      EXPECT_EQ(r.point_object[i], 0);
    } else {
      EXPECT_EQ(r.point_object[i], (*ctx.points)[i].p_cam.x() < 0 ? objects[0].id : objects[1].id);
    }
  }
}

TEST(Obstacles, AFarClusterIsOneObjectAndSeparatesWhenNear) {
  const ObstacleConfig config;
  const auto poles_at = [&](float z) {
    // Two poles 0.3 m apart: under merge_gap_m + merge_gap_per_m * z far away, over it near.
    SyntheticScene scene;
    scene.add({-0.4f, -0.25f, 0.0f, 1.5f, z});
    scene.add({0.05f, 0.2f, 0.0f, 1.5f, z});
    return objects_of(scene, config);
  };
  ASSERT_LT(0.3f, config.merge_gap_m + config.merge_gap_per_m * 4.5f);
  ASSERT_GT(0.3f, config.merge_gap_m + config.merge_gap_per_m * 1.5f);
  const auto far = poles_at(4.5f);
  ASSERT_EQ(far.size(), 1u);
  EXPECT_NEAR(far[0].size[0], 0.6, 0.05);
  EXPECT_NEAR(far[0].center[0], -0.1, 0.03);
  const auto near = poles_at(1.5f);
  ASSERT_EQ(near.size(), 2u);
  EXPECT_NEAR(near[0].center[0], -0.325, 0.03);
  EXPECT_NEAR(near[1].center[0], 0.125, 0.03);
}

TEST(Obstacles, ASignHangingFromAPoleIsAHeadHeightObjectOfItsOwn) {
  SyntheticScene scene;
  scene.add({1.0f, 1.12f, 0.0f, 2.1f, 3.0f});  // the pole
  scene.add({0.2f, 1.0f, 1.4f, 1.9f, 2.95f});  // the sign hanging from it over the path
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_TRUE(objects[0].head_height);
  EXPECT_NEAR(objects[0].center[0], 0.6, 0.05);
  EXPECT_NEAR(objects[0].center[1], SyntheticScene::kCameraHeightM - 1.65, 0.05);
  EXPECT_FALSE(objects[1].head_height);
  EXPECT_NEAR(objects[1].center[0], 1.06, 0.03);
}

TEST(Obstacles, AHangingObjectOfUnconfirmedPointsIsReportedFromItsSecondFrame) {
  // The cold start's points are one frame's disparity (confidence 1): a sign seen so in one frame
  // is tracked but not reported; seen again in the next, it is, with its id. The pole standing
  // under it is reported at once, and so is a sign of confirmed points.
  const auto frame_of = [](float confidence) {
    SyntheticScene scene;
    scene.add({1.0f, 1.12f, 0.0f, 2.1f, 3.0f});  // the pole
    scene.add({0.2f, 1.0f, 1.4f, 1.9f, 2.95f});  // the sign
    for (auto& p : scene.points()) p.confidence = confidence;
    return scene;
  };
  ObstacleSegmenter seg(ObstacleConfig{}, SceneVolume{});
  IdAllocator ids;
  SyntheticScene cold = frame_of(1);
  const auto first = seg.process(cold.context(), ids).objects;
  ASSERT_EQ(first.size(), 1u);
  EXPECT_FALSE(first[0].head_height);
  const auto second = by_x(seg.process(cold.context(), ids).objects);
  ASSERT_EQ(second.size(), 2u);
  EXPECT_TRUE(second[0].head_height);
  EXPECT_EQ(second[1].id, first[0].id);
  SyntheticScene warm = frame_of(5);
  ASSERT_EQ(objects_of(warm).size(), 2u);
}

TEST(Obstacles, ASignSeenPartlyOverABoxBeforeItIsOneHeadHeightObject) {
  // Under the sign's left end the box nearer the camera hides what is below it in the image: those
  // cells cannot tell that they hang, but none of their points is low, so they are the sign's.
  SyntheticScene scene;
  scene.add({0.2f, 1.0f, 1.4f, 1.9f, 3.5f});   // the sign over the path
  scene.add({-0.2f, 0.5f, 0.0f, 1.5f, 2.0f});  // a bin before it, right under its left end
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_FALSE(objects[0].head_height);
  EXPECT_NEAR(objects[0].center[2], 2.0, 1e-3);
  EXPECT_TRUE(objects[1].head_height);
  EXPECT_NEAR(objects[1].center[0], 0.6, 0.03);
  EXPECT_NEAR(objects[1].size[0], 0.8, 0.05);
}

TEST(Obstacles, ATrunksSideSeenOnlyHighUpStaysWithTheTrunkNotWithItsBranch) {
  // The trunk's side a little farther (another disparity bin) with its lower points missing (as
  // the fused model often leaves them): its cells hang in the air with nothing near under them in
  // the image, but the trunk stands right beside them; the branch reaches out over the path.
  SyntheticScene scene;
  scene.add({1.0f, 1.2f, 0.0f, 2.1f, 3.0f});    // the trunk
  scene.add({1.2f, 1.26f, 1.3f, 2.1f, 3.1f});   // its side, seen only high up
  scene.add({0.2f, 1.0f, 1.4f, 1.55f, 2.98f});  // the branch
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_TRUE(objects[0].head_height);
  EXPECT_NEAR(objects[0].center[0], 0.6, 0.05);
  EXPECT_NEAR(objects[0].size[0], 0.8, 0.06);
  EXPECT_FALSE(objects[1].head_height);
  EXPECT_NEAR(objects[1].center[0], 1.13, 0.03);
  EXPECT_GT(objects[1].size[0], 0.22);
}

TEST(Obstacles, ASparseHaloHangingBesideAPoleIsNoObject) {
  // Stereo fattening leaves scattered points at the pole's depth beside it against the far
  // background: above head_height_lower_m they hang in the air, but they cover a tenth of their box.
  SyntheticScene scene;
  scene.add({1.0f, 1.12f, 0.0f, 2.1f, 3.0f});      // the pole
  scene.add({0.5f, 0.85f, 1.2f, 1.9f, 3.0f}, 10);  // the halo
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_FALSE(objects[0].head_height);
  EXPECT_NEAR(objects[0].center[0], 1.06, 0.03);
  ObstacleConfig any_fill;
  any_fill.head_height_min_fill = 0;
  const auto all = objects_of(scene, any_fill);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_TRUE(all[0].head_height);
}

TEST(Obstacles, AStandingPolesBoxLeavesOutTheSparseHaloBesideIt) {
  // A 0.12 m pole 4 m ahead (21 px) with the halo of stereo fattening over 0.2 m (35 px) on its
  // left at its depth, a sixth as dense: one region, whose points' 1 % percentiles span the halo.
  SyntheticScene scene;
  scene.add({0.0f, 0.12f, 0.0f, 2.0f, 4.0f});       // the pole
  scene.add({-0.2f, -0.01f, 0.0f, 2.0f, 4.0f}, 6);  // the halo
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_NEAR(objects[0].bbox[0], 640 + 700 * 0.0 / 4.0, 3.0);
  EXPECT_NEAR(objects[0].bbox[2], 640 + 700 * 0.12 / 4.0, 3.0);
  ObstacleConfig keep_all;
  keep_all.box_min_column_share = 0;
  const auto untrimmed = objects_of(scene, keep_all);
  ASSERT_EQ(untrimmed.size(), 1u);
  EXPECT_LT(untrimmed[0].bbox[0], 640 + 700 * -0.15 / 4.0) << "the halo stretches the box";
  EXPECT_NEAR(untrimmed[0].bbox[2], objects[0].bbox[2], 1e-9);
}

TEST(Obstacles, AClusterKeepsTheColumnsOfALowerObjectAtItsEnd) {
  // A pole with a box half its height right beside it, one region far away: the box's columns
  // hold half the pole's points, solid ones, and stay in the cluster's image box.
  SyntheticScene scene;
  scene.add({0.0f, 0.12f, 0.0f, 2.0f, 4.5f});   // the pole
  scene.add({0.14f, 0.6f, 0.0f, 1.05f, 4.5f});  // the box
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_NEAR(objects[0].bbox[0], 640, 3.0);
  EXPECT_NEAR(objects[0].bbox[2], 640 + 700 * 0.6 / 4.5, 3.0);
}

TEST(Obstacles, AStreakAFewRowsTallHangingInTheAirIsNoObject) {
  // What stereo leaves along the horizon: a band 3 cm tall at head height, nothing under it.
  SyntheticScene scene;
  scene.add({-0.5f, 0.5f, 1.80f, 1.83f, 3.0f});
  scene.occlude();
  EXPECT_TRUE(objects_of(scene).empty());
  ObstacleConfig any_height;
  any_height.head_height_min_height_m = 0;
  const auto all = objects_of(scene, any_height);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_TRUE(all[0].head_height);
  // A branch 10 cm thick is kept.
  SyntheticScene branch;
  branch.add({-0.5f, 0.5f, 1.45f, 1.55f, 3.0f});
  branch.occlude();
  ASSERT_EQ(objects_of(branch).size(), 1u);
}

TEST(Obstacles, ANarrowBlobHangingInTheAirIsNoObjectUnlessTheImagesSideCutsIt) {
  // A dense blob 6 cm wide hanging 3 m ahead: the core of stereo noise near a person's head, no
  // sign or branch. At the image's side a wider object is cut to as narrow a sliver: it stays.
  SyntheticScene blob;
  blob.add({0.5f, 0.56f, 1.5f, 1.7f, 3.0f});
  EXPECT_TRUE(objects_of(blob).empty());
  ObstacleConfig any_width;
  any_width.head_height_min_width_m = 0;
  ASSERT_EQ(objects_of(blob, any_width).size(), 1u);
  SyntheticScene cut;
  cut.add({-1.9f, -1.76f, 1.5f, 1.7f, 2.0f});  // x -1.83 m (column 0) to -1.76 m in view: 7 cm
  const auto objects = objects_of(cut);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_TRUE(objects[0].head_height);
  EXPECT_LT(objects[0].bbox[2] - objects[0].bbox[0], 700 * 0.10 / 2.0);
}

TEST(Obstacles, ASparseHaloUnderABranchLeavesItsBoxToTheBranch) {
  // Stereo leaves points at a branch's depth under it where the background is far: a tenth of
  // the pixels of a band 0.25 m tall, hanging in the air with the branch. The branch is the rows
  // it fills; the halo would make its box three times as tall, and its fill drop the whole object.
  SyntheticScene scene;
  scene.add({-0.5f, 0.5f, 1.45f, 1.55f, 3.0f});     // the branch, 10 cm thick
  scene.add({-0.3f, 0.2f, 1.2f, 1.44f, 3.0f}, 10);  // the halo under it
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_TRUE(objects[0].head_height);
  EXPECT_NEAR(objects[0].bbox[1], 360 + 700 * (1.6 - 1.55) / 3.0, 3.0);
  EXPECT_NEAR(objects[0].bbox[3], 360 + 700 * (1.6 - 1.45) / 3.0, 3.0);
  EXPECT_NEAR(objects[0].size[0], 1.0, 0.05);
  EXPECT_NEAR(objects[0].center[1], SyntheticScene::kCameraHeightM - 1.5, 0.02);
}

TEST(Obstacles, ASignWithABandHiddenByANearerBranchKeepsItsRowsUnderIt) {
  // The trimming goes in from the box's first and last rows only: the rows of a sign under a
  // branch before it are the sign's, across the band the branch hides.
  SyntheticScene scene;
  scene.add({-0.5f, 0.5f, 1.3f, 1.8f, 4.5f});   // the sign
  scene.add({-0.8f, 0.8f, 1.5f, 1.62f, 2.5f});  // a branch before it, hiding its middle rows
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  const auto& sign = objects[0].center[2] > objects[1].center[2] ? objects[0] : objects[1];
  EXPECT_TRUE(sign.head_height);
  EXPECT_NEAR(sign.bbox[1], 360 + 700 * (1.6 - 1.8) / 4.5, 3.0);
  EXPECT_NEAR(sign.bbox[3], 360 + 700 * (1.6 - 1.3) / 4.5, 3.0);
}

TEST(Obstacles, AHeadHeightObjectsHeightIsTheHeightItIsSeenWith) {
  // A band 5 rows of blocks (10 px) tall at head height whose depth runs from 3 to 5 m (what
  // stereo leaves along the horizon): its camera-frame y extent grows with the depth under a
  // pitched head, the height it is seen with does not.
  SyntheticScene scene;
  for (int v = 301; v < 311; v += 2) {
    for (int u = 501; u < 781; u += 2) {
      const float z = 3.0f + 2.0f * static_cast<float>(u - 501) / 280.0f;
      fusion::SegmentationPoint p;
      p.p_cam = Eigen::Vector3f((u - 640) / 700.0f * z, (v - 360) / 700.0f * z, z);
      p.pixel = {u, v};
      p.confidence = 5;
      scene.points().push_back(p);
    }
  }
  FrameContext ctx = scene.context();
  scene::SceneObject o;
  o.bbox[1] = 300, o.bbox[3] = 310;
  o.center[2] = 4.0;
  EXPECT_NEAR(seen_height_m(ctx, o), 10 * 4.0 / 700, 1e-9);
  ObstacleConfig any_height;
  any_height.head_height_min_height_m = 0;
  const auto all = objects_of(scene, any_height);
  ASSERT_EQ(all.size(), 1u);
  ASSERT_TRUE(all[0].head_height);
  ASSERT_GT(all[0].size[1], ObstacleConfig{}.head_height_min_height_m);  // what the old test read
  EXPECT_LT(seen_height_m(ctx, all[0]), ObstacleConfig{}.head_height_min_height_m);
  EXPECT_TRUE(objects_of(scene).empty());
}

TEST(Obstacles, WhatIsSeenOverABoxIsNoHangingObject) {
  // A panel too narrow for a wall behind a narrower box: over the box only its upper part is
  // seen, all of it above head_height_lower_m, with the box nearer right under it in the
  // disparity map; beside the box the whole panel is seen.
  SyntheticScene scene;
  scene.add({-0.65f, 0.65f, 0.0f, 2.2f, 4.0f});
  scene.add({-0.4f, 0.4f, 0.0f, 1.2f, 2.5f});
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  for (const auto& o : objects) EXPECT_FALSE(o.head_height);
  // The disparity map is what tells: without it the panel's top hangs in the air.
  FrameContext ctx = scene.context();
  ctx.disparity = nullptr;
  ObstacleSegmenter seg(ObstacleConfig{}, SceneVolume{});
  IdAllocator ids;
  const auto blind = seg.process(ctx, ids).objects;
  EXPECT_TRUE(std::any_of(blind.begin(), blind.end(), [](const auto& o) { return o.head_height; }));
}

TEST(Obstacles, AWideTallPlaneIsAWallAndABoxBeforeItAnObstacle) {
  SyntheticScene scene;
  scene.add({-2.0f, 1.5f, 0.0f, 2.2f, 4.6f});  // the wall across the path
  scene.add({-0.3f, 0.3f, 0.0f, 0.9f, 2.0f});  // a box in front of it
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  const auto& wall = objects[0].center[2] > objects[1].center[2] ? objects[0] : objects[1];
  const auto& box = objects[0].center[2] > objects[1].center[2] ? objects[1] : objects[0];
  EXPECT_EQ(wall.object_class, scene::ObjectClass::kWall);
  EXPECT_EQ(box.object_class, scene::ObjectClass::kObstacle);
  EXPECT_NEAR(wall.center[2], 4.6, 1e-3);
}

TEST(Obstacles, ABoxAgainstAWallAlongThePathIsAnObjectOfItsOwn) {
  SyntheticScene scene;
  scene.add_side_wall(1.6f, 1.5f, 6.0f, 0.0f, 2.2f);
  scene.add({1.0f, 1.55f, 0.0f, 1.0f, 3.0f});  // touching the wall in the U-disparity
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].object_class, scene::ObjectClass::kObstacle);
  EXPECT_NEAR(objects[0].center[2], 3.0, 1e-3);
  // The box's strip within wall_inlier_m of the wall goes with the wall.
  EXPECT_NEAR(objects[0].center[0], 0.5 * (1.0 + 1.6 - ObstacleConfig{}.wall_inlier_m), 0.03);
  EXPECT_EQ(objects[1].object_class, scene::ObjectClass::kWall);
  EXPECT_NEAR(objects[1].center[0], 1.6, 0.06);
}

TEST(Obstacles, ATrunkWithALongBranchInOnePlaneIsNoWall) {
  // The points of a trunk and its branch lie on one vertical plane 2.3 m wide and 2.2 m tall, but
  // only the trunk's slice of it is tall: no surface to follow, a tree and a head-height branch.
  SyntheticScene scene;
  scene.add({1.0f, 1.3f, 0.0f, 2.2f, 3.0f});   // the trunk
  scene.add({-1.0f, 1.0f, 1.4f, 1.6f, 3.0f});  // the branch reaching over the path
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  for (const auto& o : objects) EXPECT_EQ(o.object_class, scene::ObjectClass::kObstacle);
  EXPECT_TRUE(objects[0].head_height);
  EXPECT_NEAR(objects[0].center[0], 0.0, 0.06);
  EXPECT_FALSE(objects[1].head_height);
  EXPECT_NEAR(objects[1].center[0], 1.15, 0.06);
}

TEST(Obstacles, APolesDepthSmearedAlongItsRayIsNoWall) {
  // Stereo noise spreads a pole's points along its viewing ray, 3.2-5.2 m: in the top view a line
  // 2 m long with points from the ground to 2 m all along it, but seen end-on.
  SyntheticScene scene;
  for (float z = 3.2f; z <= 5.2f; z += 0.05f) scene.add({-0.15f * z / 4.0f, -0.1f * z / 4.0f, 0.0f, 2.0f, z});
  const auto objects = objects_of(scene);
  ASSERT_FALSE(objects.empty());
  for (const auto& o : objects) EXPECT_EQ(o.object_class, scene::ObjectClass::kObstacle);
  ObstacleConfig end_on;
  end_on.wall_min_view_width_m = 0;
  const auto walls = objects_of(scene, end_on);
  EXPECT_TRUE(std::any_of(walls.begin(), walls.end(),
                          [](const auto& o) { return o.object_class == scene::ObjectClass::kWall; }));
}

TEST(Obstacles, TwoWallsMeetingAtACornerAreTwoWalls) {
  // The wall beside the path and the wall across it ahead touch at the corner: two surfaces.
  SyntheticScene scene;
  scene.add_side_wall(1.5f, 1.5f, 4.5f, 0.0f, 2.2f);
  scene.add({-1.0f, 1.5f, 0.0f, 2.2f, 4.5f});
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].object_class, scene::ObjectClass::kWall);
  EXPECT_NEAR(objects[0].center[2], 4.5, 0.05);
  EXPECT_EQ(objects[1].object_class, scene::ObjectClass::kWall);
  EXPECT_NEAR(objects[1].center[0], 1.5, 0.06);
}

TEST(WallPlanes, WhatStereoPutsBehindAWallIsNoObjectWhatStandsPastItsEndIs) {
  // One frame's disparity (the cold start) puts a fringe of a wall's points some tenths of a metre
  // behind its plane, along their rays: outside wall_inlier_m, no plane of their own. The wall is
  // opaque: they are no object (and do not move the wall). A box standing past the wall's end,
  // seen beside it, is one.
  SyntheticScene scene;
  scene.add({-1.5f, 1.5f, 0.0f, 2.2f, 3.5f});  // the wall across the path
  std::vector<fusion::SegmentationPoint> fringe;
  std::minstd_rand rng(7);
  std::uniform_real_distribution<float> behind(0.15f, 0.8f);
  for (std::size_t i = 0; i < scene.points().size(); i += 8) {
    fusion::SegmentationPoint p = scene.points()[i];
    if (p.p_cam.y() > SyntheticScene::kCameraHeightM - 0.3f) continue;  // well above the ground
    p.p_cam *= 1.0f + behind(rng) / p.p_cam.norm();
    fringe.push_back(p);
  }
  scene.points().insert(scene.points().end(), fringe.begin(), fringe.end());
  scene.add({2.0f, 2.5f, 0.0f, 1.2f, 4.5f});  // past the wall's end: its rays pass the wall by
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].object_class, scene::ObjectClass::kWall);
  EXPECT_NEAR(objects[0].center[2], 3.5, 0.05);
  EXPECT_EQ(objects[1].object_class, scene::ObjectClass::kObstacle);
  EXPECT_NEAR(objects[1].center[2], 4.5, 0.05);
  // Without the rule the fringe is an obstacle inside the wall.
  ObstacleConfig see_through;
  see_through.wall_occluded_depth_m = 0;
  EXPECT_GT(objects_of(scene, see_through).size(), 2u);
}

TEST(WallPlanes, WhatIsSeenOverALowerPartOfAWallIsNotHiddenByIt) {
  // A wall across the path, 2.2 m tall on the left, 1.2 m on the right; a box 0.6 m behind its
  // lower part stands 2 m tall: its upper part is seen over the wall (its top there, not the
  // wall's highest point elsewhere, says what the wall hides).
  SyntheticScene scene;
  scene.add({-1.5f, 0.0f, 0.0f, 2.2f, 3.5f});
  scene.add({0.0f, 1.5f, 0.0f, 1.2f, 3.5f});
  scene.add({0.3f, 0.9f, 0.0f, 2.0f, 4.1f});
  scene.occlude();
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  const auto& box = objects[0].center[2] > objects[1].center[2] ? objects[0] : objects[1];
  EXPECT_EQ(box.object_class, scene::ObjectClass::kObstacle);
  EXPECT_NEAR(box.center[2], 4.1, 0.05);
  EXPECT_NEAR(box.center[0], 0.6, 0.05);
}

TEST(Obstacles, ScatteredPointsOverALargeBoxAreNoObjectASurfaceIs) {
  // The same face 1 m wide and 2 m tall 3 m ahead: every 60th point of it (under 2 % of its
  // blocks, a sparse scatter) is nothing seen; every 10th (a dark, partly confirmed face) is.
  const FrontBox face{-0.5f, 0.5f, 0.0f, 2.0f, 3.0f};
  SyntheticScene scatter;
  scatter.add(face, 60);
  EXPECT_TRUE(objects_of(scatter).empty());
  ObstacleConfig any_fill;
  any_fill.min_fill = 0;
  EXPECT_EQ(objects_of(scatter, any_fill).size(), 1u);
  SyntheticScene sparse_face;
  sparse_face.add(face, 10);
  const auto objects = objects_of(sparse_face);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_NEAR(objects[0].center[2], 3.0, 0.01);
}

TEST(WallPlanes, AWallsEndsCarryItToTheNextFrameAndAPriorMakesNoWall) {
  SyntheticScene scene;
  scene.add_side_wall(1.6f, 1.5f, 4.5f, 0.0f, 2.2f);
  scene.add({-0.6f, -0.2f, 0.0f, 1.2f, 3.0f});  // a box, no wall
  const FrameContext ctx = scene.context();
  const ObstacleConfig config;
  const std::vector<std::uint8_t> selected = select_obstacle_points(ctx, config, SceneVolume{});
  const WallPoints walls = extract_walls(ctx, selected, config);
  ASSERT_EQ(walls.count, 1);
  ASSERT_EQ(walls.ends.size(), 1u);
  // The ends lie on the wall, 1 m above the ground, at its near and far visible ends.
  for (const Eigen::Vector3f& e : {walls.ends[0].first, walls.ends[0].second}) {
    EXPECT_NEAR(e.x(), 1.6, 0.05);
    EXPECT_NEAR(e.y(), SyntheticScene::kCameraHeightM - 1.0, 1e-3);
  }
  EXPECT_NEAR(std::min(walls.ends[0].first.z(), walls.ends[0].second.z()), 1.5, 0.25);
  EXPECT_NEAR(std::max(walls.ends[0].first.z(), walls.ends[0].second.z()), 4.5, 0.25);
  // As the next frame's prior it finds the same wall; a prior where no wall stands finds none.
  const WallPoints again = extract_walls(ctx, selected, config, walls.ends);
  EXPECT_EQ(again.count, 1);
  const auto on_wall = [](const WallPoints& w) {
    return std::count(w.point_wall.begin(), w.point_wall.end(), 0);
  };
  EXPECT_NEAR(static_cast<double>(on_wall(again)), static_cast<double>(on_wall(walls)),
              0.02 * on_wall(walls));
  SyntheticScene box_only;
  box_only.add({-0.6f, -0.2f, 0.0f, 1.2f, 3.0f});
  const FrameContext box_ctx = box_only.context();
  const auto box_selected = select_obstacle_points(box_ctx, config, SceneVolume{});
  const WallPoints none = extract_walls(box_ctx, box_selected, config, walls.ends);
  EXPECT_EQ(none.count, 0);
}

/// The walls extract_walls finds in the scene (occluded: what the camera sees).
WallPoints walls_of(SyntheticScene& scene, const ObstacleConfig& config = {}) {
  scene.occlude();
  const FrameContext ctx = scene.context();
  return extract_walls(ctx, select_obstacle_points(ctx, config, SceneVolume{}), config);
}

/// How many walls extract_walls finds in a scene `build` makes.
template <typename Build>
int wall_count(const Build& build, const ObstacleConfig& config = {}) {
  SyntheticScene scene;
  build(scene);
  return walls_of(scene, config).count;
}

TEST(WallPlanes, AWallCutByTheImageSideIsAWallThoughNarrowInViewAndTheCrateBeforeItAnObstacle) {
  // The wall beside the path from where it leaves the image's right side (1.75 m) to where it
  // ends 1.15 m on, under wall_min_width_m; a crate 0.3 m before it touches it in the U-disparity.
  const auto build = [](SyntheticScene& scene) {
    scene.add_side_wall(1.6f, 0.0f, 2.9f, 0.0f, 2.2f);
    scene.add({0.8f, 1.3f, 0.0f, 0.6f, 2.2f});  // the crate's front face
  };
  SyntheticScene scene;
  build(scene);
  const WallPoints walls = walls_of(scene);
  ASSERT_EQ(walls.count, 1);
  for (const Eigen::Vector3f& e : {walls.ends[0].first, walls.ends[0].second}) EXPECT_NEAR(e.x(), 1.6, 0.05);
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].object_class, scene::ObjectClass::kObstacle);
  EXPECT_NEAR(objects[0].center[2], 2.2, 1e-3);
  EXPECT_EQ(objects[1].object_class, scene::ObjectClass::kWall);
  EXPECT_NEAR(objects[1].center[0], 1.6, 0.06);
  // Without the cut rule it is too narrow: no wall plane.
  ObstacleConfig uncut;
  uncut.wall_cut_min_width_m = 100;
  EXPECT_EQ(wall_count(build, uncut), 0);
}

TEST(WallPlanes, AStripOfWallInMidViewACrateCutByTheImageSideAndAFaceAcrossAreNoWalls) {
  // The same 1.15 m of wall, 3.0-4.15 m ahead: it ends in the view at both ends, too narrow.
  SyntheticScene strip;
  strip.add_side_wall(1.6f, 3.0f, 4.15f, 0.0f, 2.2f);
  EXPECT_EQ(walls_of(strip).count, 0);
  // The long side of a crate 1.2 m tall 2.2 m to the right, from where it leaves the image's
  // right side (2.4 m) to 3.6 m: no slice is wall_cut_min_height_m tall.
  const auto crate_side = [](SyntheticScene& scene) { scene.add_side_wall(2.2f, 0.0f, 3.6f, 0.0f, 1.2f); };
  EXPECT_EQ(wall_count(crate_side), 0);
  ObstacleConfig low;  // the height bar is what keeps it an obstacle
  low.wall_cut_min_height_m = 0.8f;
  EXPECT_EQ(wall_count(crate_side, low), 1);
  // A line across the path that reaches the image's side at its far end is no cut wall: a face
  // 1.0 m wide ahead, its right end leaving the image.
  SyntheticScene across;
  across.add({1.0f, 3.0f, 0.0f, 2.2f, 2.0f});
  EXPECT_EQ(walls_of(across).count, 0);
}

TEST(WallPlanes, TwoTallThingsAGapApartOnALineCutByTheImageSideAreNoWall) {
  // Two panels on one line beside the path, each 0.4 m long (the first leaving the image's right
  // side at 1.75 m), 0.4 m apart: one run of slices, over wall_cut_min_width_m of tall slices in
  // all (each panel may cover three 0.2 m slices), but no surface.
  const auto build = [](SyntheticScene& scene) {
    scene.add_side_wall(1.6f, 0.0f, 2.15f, 0.0f, 2.2f);
    scene.add_side_wall(1.6f, 2.55f, 2.95f, 0.0f, 2.2f);
  };
  EXPECT_EQ(wall_count(build), 0);
  ObstacleConfig narrow;  // each panel alone is a cut wall this narrow
  narrow.wall_cut_min_width_m = 0.4f;
  EXPECT_EQ(wall_count(build, narrow), 1);
}

TEST(WallPlanes, ACutStripAlongAWallFoundIsThatWallNoSecondOne) {
  // The wall beside the path, and 0.25 m behind it a strip of stereo's depth smear from the
  // image's right side 1.3 m on (not occluded: stereo put it there).
  const auto walls_with = [](const ObstacleConfig& config) {
    SyntheticScene scene;
    scene.add_side_wall(1.6f, 0.0f, 6.0f, 0.0f, 2.2f);
    scene.add_side_wall(1.85f, 0.0f, 3.3f, 0.0f, 2.2f);
    const FrameContext ctx = scene.context();
    return extract_walls(ctx, select_obstacle_points(ctx, config, SceneVolume{}), config).count;
  };
  EXPECT_EQ(walls_with(ObstacleConfig{}), 1);
  ObstacleConfig apart;  // the wall hides the strip behind it: no second wall either
  apart.wall_cut_apart_m = 0;
  EXPECT_EQ(walls_with(apart), 1);
  apart.wall_occluded_depth_m = 0;  // without both rules the strip is a cut wall of its own
  EXPECT_EQ(walls_with(apart), 2);
}

TEST(Obstacles, AnObjectMostlyDynamicIsDynamic) {
  SyntheticScene scene;
  scene.add({-0.5f, -0.1f, 0.0f, 1.7f, 3.0f, true});
  scene.add({0.8f, 1.2f, 0.0f, 1.0f, 3.0f});
  const auto objects = objects_of(scene);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_TRUE(objects[0].dynamic);
  EXPECT_FALSE(objects[1].dynamic);
}

TEST(Obstacles, SomethingHangingInTheAirThatMovesIsNoObjectAStandingPersonIs) {
  // A patch of dynamic points at head height with nothing under it: no sign or branch moves.
  SyntheticScene hanging;
  hanging.add({-0.4f, 0.4f, 1.4f, 1.8f, 3.0f, true});
  hanging.occlude();
  EXPECT_TRUE(objects_of(hanging).empty());
  // The same patch static is a head-height object; a person standing on the ground is an object.
  SyntheticScene sign;
  sign.add({-0.4f, 0.4f, 1.4f, 1.8f, 3.0f});
  sign.occlude();
  const auto signs = objects_of(sign);
  ASSERT_EQ(signs.size(), 1u);
  EXPECT_TRUE(signs[0].head_height);
  SyntheticScene person;
  person.add({-0.25f, 0.25f, 0.0f, 1.8f, 3.0f, true});
  person.occlude();
  const auto people = objects_of(person);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_TRUE(people[0].dynamic);
  EXPECT_FALSE(people[0].head_height);
}

/// Adds a box's front face at depth z whose points scatter evenly in depth over z +- spread (four
/// levels over each 2x2 of blocks: the depth noise of stereo at that range).
void add_noisy_face(SyntheticScene& scene, FrontBox b, float spread) {
  const std::size_t first = scene.points().size();
  scene.add(b);
  auto& pts = scene.points();
  for (std::size_t i = first; i < pts.size(); ++i) {
    const int level = 2 * ((pts[i].pixel.y / 2) % 2) + (pts[i].pixel.x / 2) % 2;  // 0..3
    const float z = b.z + spread * (-1.0f + 2.0f * static_cast<float>(level) / 3.0f);
    pts[i].p_cam *= z / pts[i].p_cam.z();
  }
}

TEST(Obstacles, ABoxJustPastTheVolumesFarBoundIsNoObjectOneJustInsideIs) {
  // The VOI ends 5 m ahead; the fused model's points reach a little past it. A box whose face
  // stands at 5.05 m shows a quarter of its points inside (its depths spread over +-0.1 m): its
  // surface is past the bound. One at 4.95 m is inside, though a quarter of its points lie past.
  const SceneVolume voi;
  ASSERT_FLOAT_EQ(static_cast<float>(voi.forward_m), 5.0f);
  const auto found = [&](float z, const ObstacleConfig& config) {
    SyntheticScene scene;
    add_noisy_face(scene, {-0.4f, 0.4f, 0.0f, 1.0f, z}, 0.1f);
    FrameContext ctx = scene.context(voi);
    ObstacleSegmenter seg(config, voi);
    IdAllocator ids;
    return seg.process(ctx, ids).objects;
  };
  ObstacleConfig by_point;  // the VOI decided point by point: the fringe is an object
  by_point.far_bound_max_share = 1.0f;
  EXPECT_EQ(found(5.05f, by_point).size(), 1u);
  EXPECT_TRUE(found(5.05f, ObstacleConfig{}).empty());
  const auto inside = found(4.95f, ObstacleConfig{});
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_NEAR(inside[0].center[0], 0.0, 0.05);
  // A box wholly inside, 4.7 m ahead, before a wall past the bound: the wall's points in its
  // image box are more than its own, but deeper than one object reaches.
  SyntheticScene before_wall;
  before_wall.add({-0.3f, 0.3f, 0.0f, 1.0f, 4.7f});
  before_wall.add({-2.0f, 2.0f, 0.0f, 2.2f, 5.2f});
  before_wall.occlude();
  FrameContext ctx = before_wall.context(voi);
  ObstacleSegmenter seg(ObstacleConfig{}, voi);
  IdAllocator ids;
  const auto objects = seg.process(ctx, ids).objects;
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_NEAR(objects[0].center[2], 4.7, 0.01);
}

/// A walk of 5 frames: the camera walks 0.1 m a frame (T_curr_prev) towards a static box and a
/// person walking right; a new box comes in frame 3. The scene of `frame`, its points carrying
/// their previous pixels from frame 1 on.
SyntheticScene walk_scene(int frame, const Eigen::Isometry3d& T_curr_prev) {
  SyntheticScene scene;
  const float step = 0.1f * static_cast<float>(frame);
  scene.add({0.6f, 1.1f, 0.0f, 0.9f, 4.0f - step});
  scene.add({-1.2f + step, -0.8f + step, 0.0f, 1.7f, 3.5f - step, true});
  if (frame == 3) scene.add({-2.0f, -1.6f, 0.0f, 1.0f, 2.0f});  // a new box
  if (frame > 0) scene.set_previous_pixels(T_curr_prev);
  return scene;
}

/// The walk's context of `frame`: from frame 1 on with the motion and the previous labels.
FrameContext walk_context(SyntheticScene& scene, int frame, const Eigen::Isometry3d& T_curr_prev,
                          const cv::Mat& previous_labels) {
  FrameContext ctx = scene.context();
  if (frame > 0) {
    ctx.T_curr_prev = T_curr_prev;
    ctx.motion_confidence = 1;
    ctx.previous_labels = &previous_labels;
  }
  return ctx;
}

TEST(Obstacles, IdsStayAcrossFramesThroughThePointsAndForPeopleThroughTheBoxes) {
  // The walk (walk_scene).
  ObstacleSegmenter seg(ObstacleConfig{}, SceneVolume{});
  IdAllocator ids;
  cv::Mat previous_labels;
  Eigen::Isometry3d T_curr_prev = Eigen::Isometry3d::Identity();
  T_curr_prev.translation() = Eigen::Vector3d(0, 0, -0.1);
  int box_id = 0, person_id = 0;
  for (int frame = 0; frame < 5; ++frame) {
    SyntheticScene scene = walk_scene(frame, T_curr_prev);
    const FrameContext ctx = walk_context(scene, frame, T_curr_prev, previous_labels);
    const ObstacleResult r = seg.process(ctx, ids);
    const auto objects = by_x(r.objects);
    ASSERT_EQ(objects.size(), frame == 3 ? 3u : 2u) << "frame " << frame;
    const auto& person = objects[objects.size() - 2];
    const auto& box = objects.back();
    ASSERT_TRUE(person.dynamic);
    if (frame == 0) {
      box_id = box.id;
      person_id = person.id;
    }
    EXPECT_EQ(box.id, box_id) << "frame " << frame;
    EXPECT_EQ(person.id, person_id) << "frame " << frame;
    if (frame == 3) {
      EXPECT_NE(objects[0].id, box_id);
      EXPECT_NE(objects[0].id, person_id);
    }
    previous_labels = scene.labels(r.point_object);
  }
}

TEST(Obstacles, FindDrawsNoIdsAndAssignIdsAfterItIsProcessAfterTheOtherDraws) {
  // The stage draws the negatives' ids between find and assign_ids (segmentation_stage.cpp): the
  // objects, ids and points' ids are those of process called after those draws, frame by frame
  // through the walk (walk_scene).
  ObstacleSegmenter split(ObstacleConfig{}, SceneVolume{}), whole(ObstacleConfig{}, SceneVolume{});
  IdAllocator split_ids, whole_ids;
  cv::Mat previous_labels;
  Eigen::Isometry3d T_curr_prev = Eigen::Isometry3d::Identity();
  T_curr_prev.translation() = Eigen::Vector3d(0, 0, -0.1);
  for (int frame = 0; frame < 5; ++frame) {
    SyntheticScene scene = walk_scene(frame, T_curr_prev);
    const FrameContext ctx = walk_context(scene, frame, T_curr_prev, previous_labels);
    ObstacleCandidates found = split.find(ctx);
    const int other = split_ids.next();                       // another segmenter's id, drawn after find
    EXPECT_EQ(other, whole_ids.next()) << "frame " << frame;  // find drew none
    const ObstacleResult a = split.assign_ids(std::move(found), split_ids);
    const ObstacleResult b = whole.process(ctx, whole_ids);
    ASSERT_EQ(a.objects.size(), frame == 3 ? 3u : 2u) << "frame " << frame;
    ASSERT_EQ(a.objects.size(), b.objects.size()) << "frame " << frame;
    for (std::size_t k = 0; k < a.objects.size(); ++k) {
      EXPECT_GT(a.objects[k].id, 0);
      EXPECT_EQ(a.objects[k].id, b.objects[k].id) << "frame " << frame;
      EXPECT_TRUE(std::equal(std::begin(a.objects[k].bbox), std::end(a.objects[k].bbox),
                             std::begin(b.objects[k].bbox)))
          << "frame " << frame;
      EXPECT_EQ(a.objects[k].object_class, b.objects[k].object_class) << "frame " << frame;
    }
    EXPECT_EQ(a.point_object, b.point_object) << "frame " << frame;
    previous_labels = scene.labels(b.point_object);
  }
  EXPECT_EQ(split_ids.next(), whole_ids.next());  // as many ids drawn in all
}

TEST(Obstacles, SuperpixelsGiveTheirDominantIdToAllTheirObstaclePoints) {
  SyntheticScene scene;
  scene.add({-0.6f, 0.0f, 0.0f, 1.2f, 3.0f});
  FrameContext ctx = scene.context();
  // Superpixels of 64x64 px; one region over the box, one stray point in another region.
  ctx.superpixel_scale = 64;
  ctx.superpixels = cv::Mat(720 / 64 + 1, 1280 / 64, CV_32S);
  for (int r = 0; r < ctx.superpixels.rows; ++r)
    for (int c = 0; c < ctx.superpixels.cols; ++c)
      ctx.superpixels.at<int>(r, c) = r * ctx.superpixels.cols + c;
  ctx.superpixel_count = ctx.superpixels.rows * ctx.superpixels.cols;
  std::vector<std::uint8_t> selected(ctx.points->size(), 1);
  std::vector<int> point_region(ctx.points->size(), 0);
  point_region[0] = 1;   // a stray label ...
  point_region[1] = -1;  // ... and a point without one, both on the box's first superpixel
  ASSERT_EQ(ctx.superpixel_of((*ctx.points)[0].pixel), ctx.superpixel_of((*ctx.points)[1].pixel));
  refine_over_superpixels(ctx, selected, ObstacleConfig{}, 2, point_region);
  EXPECT_TRUE(std::all_of(point_region.begin(), point_region.end(), [](int r) { return r == 0; }));
}

TEST(Obstacles, ASuperpixelGivesItsIdOnlyToThePointsAtItsRegionsDepth) {
  // A superpixel across a sign's lower edge holds points of the wall 1.5 m behind it: they are
  // not the sign's, whatever the superpixel's dominant region.
  SyntheticScene scene;
  scene.add({-0.6f, 0.0f, 1.3f, 1.7f, 1.5f});   // the sign
  scene.add({-0.6f, 0.0f, 0.2f, 1.29f, 3.0f});  // the wall behind, under it in the image
  FrameContext ctx = scene.context();
  ctx.superpixel_scale = 1280;  // one superpixel for the whole image
  ctx.superpixels = cv::Mat(1, 1, CV_32S, cv::Scalar(0));
  ctx.superpixel_count = 1;
  std::vector<std::uint8_t> selected(ctx.points->size(), 1);
  std::vector<int> point_region(ctx.points->size());
  int sign_points = 0;
  for (std::size_t i = 0; i < point_region.size(); ++i) {
    const bool sign = (*ctx.points)[i].p_cam.z() < 2.0f;
    point_region[i] = sign ? 0 : -1;
    sign_points += sign ? 1 : 0;
  }
  // A few of the wall's points carry another region; the sign's points dominate.
  for (std::size_t i = 0, k = 0; i < point_region.size() && k < 10; ++i) {
    if (point_region[i] < 0) point_region[i] = 1, ++k;
  }
  refine_over_superpixels(ctx, selected, ObstacleConfig{}, 2, point_region);
  int sign_now = 0;
  for (std::size_t i = 0; i < point_region.size(); ++i) {
    const bool sign = (*ctx.points)[i].p_cam.z() < 2.0f;
    EXPECT_EQ(point_region[i] == 0, sign);
    sign_now += point_region[i] == 0 ? 1 : 0;
  }
  EXPECT_EQ(sign_now, sign_points);
  EXPECT_EQ(std::count(point_region.begin(), point_region.end(), 1), 10);
}

TEST(ObjectTracker, AnObjectWhoseClassFlipsKeepsItsIdOnlyByALargeOverlap) {
  // Two people side by side, merged, fit a plane like a wall for a frame: their points carry no
  // labels (re-created every frame), but the "wall" is where the obstacle was.
  ObjectTracker tracker{ObstacleConfig{}};
  IdAllocator ids;
  TrackCandidate people;
  people.points = 3000;
  people.box = {Eigen::Vector3f(-0.4f, -0.2f, 3.0f), Eigen::Vector3f(0.5f, 1.4f, 3.6f)};
  const int id = tracker.assign({people}, Eigen::Isometry3d::Identity(), ids).at(0);
  TrackCandidate as_wall = people;
  as_wall.wall = true;
  as_wall.box.hi.x() += 0.2f;
  EXPECT_EQ(tracker.assign({as_wall}, Eigen::Isometry3d::Identity(), ids).at(0), id);
  // A wall merely near an obstacle (a bin standing against it) takes nothing from it.
  ObjectTracker other{ObstacleConfig{}};
  TrackCandidate bin;
  bin.points = 800;
  bin.box = {Eigen::Vector3f(1.2f, 0.6f, 3.0f), Eigen::Vector3f(1.7f, 1.6f, 3.5f)};
  const int bin_id = other.assign({bin}, Eigen::Isometry3d::Identity(), ids).at(0);
  TrackCandidate wall;
  wall.points = 20000;
  wall.wall = true;
  wall.box = {Eigen::Vector3f(1.6f, -1.6f, 1.5f), Eigen::Vector3f(1.9f, 1.6f, 5.0f)};
  EXPECT_NE(other.assign({wall}, Eigen::Isometry3d::Identity(), ids).at(0), bin_id);
}

TEST(ObjectTracker, AGhostCarryingAPersonsLabelsDoesNotTakeItsIdFromThePerson) {
  // A person crossing: its points are re-created every frame and carry no previous label, the
  // small trail left where it was does. The person, overlapping its track, keeps the id.
  ObjectTracker tracker{ObstacleConfig{}};
  IdAllocator ids;
  TrackCandidate person;
  person.points = 2000;
  person.box = {Eigen::Vector3f(0.0f, -0.2f, 2.5f), Eigen::Vector3f(0.45f, 1.4f, 2.9f)};
  const int id = tracker.assign({person}, Eigen::Isometry3d::Identity(), ids).at(0);
  TrackCandidate moved = person;
  moved.box.lo.x() += 0.1f;
  moved.box.hi.x() += 0.1f;
  TrackCandidate trail;
  trail.points = 150;
  trail.previous_id = id;
  trail.previous_votes = 140;
  trail.box = {Eigen::Vector3f(-0.1f, -0.3f, 2.4f), Eigen::Vector3f(0.08f, -0.1f, 2.7f)};
  const auto next = tracker.assign({moved, trail}, Eigen::Isometry3d::Identity(), ids);
  EXPECT_EQ(next.at(0), id);
  EXPECT_NE(next.at(1), id);
  // Alone, a region carrying the labels keeps the id.
  ObjectTracker alone{ObstacleConfig{}};
  const int first = alone.assign({person}, Eigen::Isometry3d::Identity(), ids).at(0);
  TrackCandidate same = person;
  same.previous_id = first;
  same.previous_votes = 1500;
  EXPECT_EQ(alone.assign({same}, Eigen::Isometry3d::Identity(), ids).at(0), first);
  // A larger region carrying labels of its own nearer the smaller one's last place than the
  // smaller one is now (a trunk beside its branch, whose points were found farther) takes nothing.
  ObjectTracker pair{ObstacleConfig{}};
  TrackCandidate trunk, branch;
  trunk.points = 1000;
  trunk.box = {Eigen::Vector3f(0.3f, 0.0f, 2.0f), Eigen::Vector3f(0.8f, 0.5f, 2.5f)};
  branch.points = 100;
  branch.box = {Eigen::Vector3f(0.0f, 0.0f, 2.0f), Eigen::Vector3f(0.2f, 0.2f, 2.2f)};
  const auto pair_ids = pair.assign({trunk, branch}, Eigen::Isometry3d::Identity(), ids);
  trunk.previous_id = pair_ids[0];
  trunk.previous_votes = 900;
  trunk.box.lo.x() = 0.0f;
  branch.previous_id = pair_ids[1];
  branch.previous_votes = 90;
  branch.box.lo.z() += 0.6f;
  branch.box.hi.z() += 0.6f;
  const auto again = pair.assign({trunk, branch}, Eigen::Isometry3d::Identity(), ids);
  EXPECT_EQ(again[0], pair_ids[0]);
  EXPECT_EQ(again[1], pair_ids[1]);
}

}  // namespace
}  // namespace sov::segmentation
