#include <cmath>

#include <gtest/gtest.h>

#include "sov/eval/scene_metrics.h"
#include "sov/scene/labels.h"

namespace sov::eval {
namespace {

using scene::ObjectClass;

constexpr double kPi = 3.14159265358979323846;

scene::GroundPlane level_ground(double height_m) {
  scene::GroundPlane g;
  g.normal[0] = 0, g.normal[1] = -1, g.normal[2] = 0;
  g.d = height_m;
  g.camera_height_m = height_m;
  return g;
}

scene::SceneObject object(int id, ObjectClass c, Box b) {
  scene::SceneObject o;
  o.id = id;
  o.object_class = c;
  o.bbox[0] = b.u0, o.bbox[1] = b.v0, o.bbox[2] = b.u1, o.bbox[3] = b.v1;
  return o;
}

TruthObject truth(int id, ObjectClass c, Box b, bool care = true) {
  TruthObject t;
  t.object = object(id, c, b);
  t.voi_pixels = care ? 1000 : 10;
  t.care = care;
  return t;
}

TEST(GroundVoiMask, KeepsPointsInsideTheBoxAboveALevelGround) {
  // f = 50 px, principal point (50, 50): pixel centre rays at the image edges are ~0.99 z off axis.
  cv::Mat depth = cv::Mat::zeros(100, 100, CV_32F);
  depth.at<float>(50, 49) = 4.9f;  // straight ahead, 4.9 m
  depth.at<float>(50, 48) = 5.1f;  // 5.1 m: beyond the 5 m
  depth.at<float>(49, 99) = 2.0f;  // 1.98 m to the right
  depth.at<float>(48, 99) = 3.0f;  // 2.97 m to the right: beyond 2.5 m
  depth.at<float>(0, 49) = 0.5f;   // 0.495 m above the camera: 2.095 m above the ground
  depth.at<float>(1, 49) = 2.0f;   // 1.94 m above the camera: 3.54 m above the ground
  depth.at<float>(99, 49) = 3.0f;  // 1.37 m below the ground (the VOI reaches 2 m down)
  depth.at<float>(98, 49) = 4.0f;  // 2.28 m below the ground
  const cv::Mat m = ground_voi_mask(depth, 50, 50, 50, level_ground(1.6));
  EXPECT_EQ(m.at<std::uint8_t>(50, 49), 255);
  EXPECT_EQ(m.at<std::uint8_t>(50, 48), 0);
  EXPECT_EQ(m.at<std::uint8_t>(49, 99), 255);
  EXPECT_EQ(m.at<std::uint8_t>(48, 99), 0);
  EXPECT_EQ(m.at<std::uint8_t>(0, 49), 255);
  EXPECT_EQ(m.at<std::uint8_t>(1, 49), 0);
  EXPECT_EQ(m.at<std::uint8_t>(99, 49), 255);
  EXPECT_EQ(m.at<std::uint8_t>(98, 49), 0);
  EXPECT_EQ(cv::countNonZero(m), 4) << "pixels without depth are outside";
}

TEST(GroundVoiMask, MeasuresForwardAlongTheGroundForAPitchedCamera) {
  // Camera pitched down by 30 deg: up = (0, -cos, -sin), forward on the ground = (0, -sin, cos).
  const double th = 30 * kPi / 180;
  scene::GroundPlane g = level_ground(1.6);
  g.normal[1] = -std::cos(th), g.normal[2] = -std::sin(th);
  const double f = 100, c = 50;
  cv::Mat depth = cv::Mat::zeros(101, 101, CV_32F);
  // Depth z along the pixel centre ray of (u, v) that puts the point `forward` metres ahead.
  auto set = [&](int u, int v, double forward) {
    const double ry = (v + 0.5 - c) / f, fwd_dot_ray = -std::sin(th) * ry + std::cos(th);
    depth.at<float>(v, u) = static_cast<float>(forward / fwd_dot_ray);
  };
  set(50, 50, 4.9);
  set(51, 50, 5.1);
  set(50, 45, 4.99);
  set(51, 45, 5.01);
  const cv::Mat m = ground_voi_mask(depth, f, c, c, g);
  EXPECT_EQ(m.at<std::uint8_t>(50, 50), 255);
  EXPECT_EQ(m.at<std::uint8_t>(50, 51), 0);
  EXPECT_EQ(m.at<std::uint8_t>(45, 50), 255);
  EXPECT_EQ(m.at<std::uint8_t>(45, 51), 0);
}

TEST(Boxes, IouContainmentAndUnion) {
  const Box a{0, 0, 10, 10}, b{5, 0, 15, 10}, inner{2, 2, 4, 4};
  EXPECT_DOUBLE_EQ(intersection_area(a, b), 50);
  EXPECT_DOUBLE_EQ(box_iou(a, b), 50.0 / 150.0);
  EXPECT_DOUBLE_EQ(box_iou(a, a), 1.0);
  EXPECT_DOUBLE_EQ(box_iou(a, Box{20, 20, 30, 30}), 0.0);
  EXPECT_DOUBLE_EQ(fraction_inside(inner, a), 1.0);
  EXPECT_DOUBLE_EQ(fraction_inside(a, inner), 0.04);
  EXPECT_DOUBLE_EQ(fraction_inside(Box{}, a), 0.0) << "an empty box is inside nothing";
  const Box u = union_box(a, b);
  EXPECT_DOUBLE_EQ(u.u0, 0);
  EXPECT_DOUBLE_EQ(u.u1, 15);
  const Box e = union_box(Box{}, inner);
  EXPECT_DOUBLE_EQ(e.u0, 2) << "the empty box does not stretch the union to the origin";
}

TEST(LabelRegions, CountsObjectPixelsInsideTheMaskWithTheirBox) {
  cv::Mat labels(4, 6, CV_16U, cv::Scalar(scene::kLabelGround));
  labels.at<std::uint16_t>(1, 1) = 5;
  labels.at<std::uint16_t>(2, 3) = 5;
  labels.at<std::uint16_t>(3, 5) = 5;  // outside the mask
  labels.at<std::uint16_t>(0, 0) = 7;
  labels.at<std::uint16_t>(0, 1) = scene::kLabelNone;
  cv::Mat mask(4, 6, CV_8U, cv::Scalar(255));
  mask.at<std::uint8_t>(3, 5) = 0;
  const auto r = label_regions(labels, mask);
  ASSERT_EQ(r.size(), 2u) << "ground and none are not objects";
  const LabelRegion& five = r.at(5);
  EXPECT_EQ(five.pixels, 2);
  EXPECT_DOUBLE_EQ(five.box.u0, 1);
  EXPECT_DOUBLE_EQ(five.box.v0, 1);
  EXPECT_DOUBLE_EQ(five.box.u1, 4) << "pixel corners: last column + 1";
  EXPECT_DOUBLE_EQ(five.box.v1, 3);
  EXPECT_EQ(r.at(7).pixels, 1);
}

TEST(GroundPixelIou, IntersectionOverUnionInsideTheMask) {
  cv::Mat truth(1, 6, CV_16U, cv::Scalar(scene::kLabelGround));
  cv::Mat ours = truth.clone();
  ours.at<std::uint16_t>(0, 0) = 3;                   // missed ground
  truth.at<std::uint16_t>(0, 1) = 3;                  // ground where there is an object
  truth.at<std::uint16_t>(0, 5) = scene::kLabelNone;  // outside the mask anyway
  ours.at<std::uint16_t>(0, 5) = scene::kLabelGround;
  cv::Mat mask(1, 6, CV_8U, cv::Scalar(255));
  mask.at<std::uint8_t>(0, 5) = 0;
  const PixelIou r = ground_pixel_iou(ours, truth, mask);
  EXPECT_EQ(r.intersection, 3);
  EXPECT_EQ(r.union_pixels, 5);
  EXPECT_DOUBLE_EQ(r.iou(), 0.6);
}

TEST(PlaneError, AngleBetweenNormalsAndCameraHeight) {
  const scene::GroundPlane gt = level_ground(1.6);
  scene::GroundPlane ours = level_ground(1.65);
  const double a = 2 * kPi / 180;
  ours.normal[1] = -std::cos(a), ours.normal[2] = std::sin(a);
  const PlaneError e = plane_error(ours, gt);
  EXPECT_NEAR(e.angle_deg, 2.0, 1e-9);
  EXPECT_NEAR(e.height_m, 0.05, 1e-12);
  // The same plane written with a normal of length 2 has no error.
  scene::GroundPlane scaled = gt;
  scaled.normal[1] = -2, scaled.d = 3.2;
  const PlaneError z = plane_error(scaled, gt);
  EXPECT_DOUBLE_EQ(z.angle_deg, 0.0);
  EXPECT_DOUBLE_EQ(z.height_m, 0.0);
}

TEST(TruthObjects, TakeTheVoiBoxAndMarkSmallOnesDontCare) {
  scene::SceneFrame f;
  f.objects = {
      object(1, ObjectClass::kWall, {0, 0, 100, 100}), object(2, ObjectClass::kObstacle, {0, 0, 5, 5}),
      object(3, ObjectClass::kNegative, {0, 0, 9, 9}), object(4, ObjectClass::kObstacle, {1, 1, 2, 2})};
  std::map<int, LabelRegion> regions;
  regions[1] = LabelRegion{600, Box{50, 10, 100, 90}};
  regions[2] = LabelRegion{20, Box{0, 0, 5, 5}};
  regions[3] = LabelRegion{900, Box{0, 0, 9, 9}};  // object 4 has no VOI pixel
  const auto t = truth_objects(f, regions, {ObjectClass::kObstacle, ObjectClass::kWall}, 500);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].object.id, 1);
  EXPECT_DOUBLE_EQ(t[0].object.bbox[0], 50) << "the box of the VOI pixels, not objects.jsonl's";
  EXPECT_DOUBLE_EQ(t[0].object.bbox[3], 90);
  EXPECT_TRUE(t[0].care);
  EXPECT_EQ(t[1].object.id, 2);
  EXPECT_FALSE(t[1].care);

  const scene::SceneFrame perfect = truth_as_detections(f, regions);
  ASSERT_EQ(perfect.objects.size(), 3u) << "object 4 is outside the VOI";
  EXPECT_DOUBLE_EQ(perfect.objects[0].bbox[1], 10);
}

TEST(MatchDetections, GreedyHighestIouFirstOneToOne) {
  // Detection 0 overlaps both truths; it is truth 1's best pair, so truth 0 goes to detection 1.
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 10, 10}),
                                       truth(2, ObjectClass::kObstacle, {2, 0, 12, 10})};
  const std::vector<scene::SceneObject> dets = {object(7, ObjectClass::kObstacle, {2, 0, 12, 10}),
                                                object(8, ObjectClass::kObstacle, {0, 0, 9, 10})};
  const FrameMatch m = match_detections(gt, dets, MatchRule{});
  EXPECT_EQ(m.truth_detection[0], 1);
  EXPECT_EQ(m.truth_detection[1], 0);
  EXPECT_EQ(m.outcome[0], DetectionOutcome::kTruePositive);
  EXPECT_EQ(m.outcome[1], DetectionOutcome::kTruePositive);
}

TEST(MatchDetections, BelowTheIouThresholdIsAMissAndAFalsePositive) {
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 10, 10})};
  const std::vector<scene::SceneObject> dets = {object(7, ObjectClass::kObstacle, {5, 0, 15, 10})};
  const FrameMatch m = match_detections(gt, dets, MatchRule{});
  EXPECT_EQ(m.truth_detection[0], -1);
  EXPECT_EQ(m.outcome[0], DetectionOutcome::kFalsePositive);
}

TEST(MatchDetections, AMergedClusterRecallsEveryObjectItHolds) {
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 10, 10}),
                                       truth(2, ObjectClass::kObstacle, {10, 0, 20, 10}),
                                       truth(3, ObjectClass::kObstacle, {50, 50, 60, 60})};
  const std::vector<scene::SceneObject> dets = {object(7, ObjectClass::kObstacle, {0, 0, 21, 10})};
  const FrameMatch m = match_detections(gt, dets, MatchRule{});
  EXPECT_EQ(m.truth_detection[0], 0);
  EXPECT_EQ(m.truth_detection[1], 0);
  EXPECT_TRUE(m.truth_merged[0] && m.truth_merged[1]);
  EXPECT_EQ(m.truth_detection[2], -1);
  EXPECT_EQ(m.outcome[0], DetectionOutcome::kTruePositive);
  EXPECT_TRUE(m.detection_merged[0]);

  MatchRule no_merge;
  no_merge.merge_allowance = false;
  const FrameMatch strict = match_detections(gt, dets, no_merge);
  EXPECT_EQ(strict.truth_detection[0], -1) << "IoU 10/21 < 0.5 without the allowance";
  EXPECT_EQ(strict.outcome[0], DetectionOutcome::kFalsePositive);
}

TEST(MatchDetections, AClusterWhoseBoxFitsItsLargestObjectRecallsTheOthersItHolds) {
  // A large crate with a small one beside it and one partly hidden before it, one detection over
  // the three: IoU 0.87 with the large crate alone, 0.92 with the cluster's box. Its better fit
  // must not lose the small ones that a looser box over the same cluster, matching none of them
  // one-to-one, recalls.
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 80, 100}),
                                       truth(2, ObjectClass::kObstacle, {80, 20, 100, 100}),
                                       truth(3, ObjectClass::kObstacle, {30, 40, 60, 100}),
                                       truth(4, ObjectClass::kObstacle, {200, 0, 220, 100})};
  const std::vector<scene::SceneObject> tight = {object(7, ObjectClass::kObstacle, {0, 0, 92, 100})};
  const FrameMatch m = match_detections(gt, tight, MatchRule{});
  EXPECT_EQ(m.truth_detection[0], 0);
  EXPECT_FALSE(m.truth_merged[0]) << "its one-to-one match stays one";
  EXPECT_EQ(m.truth_detection[1], 0);
  EXPECT_EQ(m.truth_detection[2], 0);
  EXPECT_TRUE(m.truth_merged[1] && m.truth_merged[2]);
  EXPECT_EQ(m.truth_detection[3], -1);
  EXPECT_EQ(m.outcome[0], DetectionOutcome::kTruePositive);
  EXPECT_TRUE(m.detection_merged[0]);
  const std::vector<scene::SceneObject> loose = {object(7, ObjectClass::kObstacle, {0, 0, 100, 170})};
  const FrameMatch l = match_detections(gt, loose, MatchRule{});
  EXPECT_TRUE(l.truth_merged[0]) << "IoU 0.47 with the large crate, 0.59 with the cluster";
  EXPECT_EQ(l.truth_detection[0], 0);
  EXPECT_EQ(l.truth_detection[1], 0);
  EXPECT_EQ(l.truth_detection[2], 0);

  // A box over the large crate's upper part holds less than half of each small one's box: it
  // matches the large crate one-to-one and recalls nothing else.
  const std::vector<scene::SceneObject> narrow = {object(7, ObjectClass::kObstacle, {0, 0, 90, 60})};
  const FrameMatch n = match_detections(gt, narrow, MatchRule{});
  EXPECT_EQ(n.truth_detection[0], 0);
  EXPECT_EQ(n.truth_detection[1], -1);
  EXPECT_FALSE(n.detection_merged[0]);

  // A wall matched one-to-one holds what stands before it without a cluster of it.
  const std::vector<scene::SceneObject> wall = {object(7, ObjectClass::kWall, {0, 0, 92, 100})};
  const FrameMatch w = match_detections(gt, wall, MatchRule{});
  EXPECT_EQ(w.truth_detection[0], 0);
  EXPECT_EQ(w.truth_detection[1], -1);
  EXPECT_EQ(w.truth_detection[2], -1);
  EXPECT_FALSE(w.detection_merged[0]);
}

TEST(MatchDetections, AOneToOneMatchHoldingOnlyMatchedObjectsIsNoCluster) {
  // A box before a wider one, each detected on its own: the wider one's detection holds both,
  // but every object it holds has a match, so it stays a plain one-to-one match.
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 100, 100}),
                                       truth(2, ObjectClass::kObstacle, {40, 50, 60, 100})};
  const std::vector<scene::SceneObject> dets = {object(7, ObjectClass::kObstacle, {0, 0, 100, 100}),
                                                object(8, ObjectClass::kObstacle, {40, 50, 60, 100})};
  const FrameMatch m = match_detections(gt, dets, MatchRule{});
  EXPECT_EQ(m.truth_detection[0], 0);
  EXPECT_EQ(m.truth_detection[1], 1);
  EXPECT_FALSE(m.detection_merged[0]);
  EXPECT_FALSE(m.truth_merged[0] || m.truth_merged[1]);
}

TEST(MatchDetections, AClusterMuchLargerThanItsObjectsIsNoMerge) {
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 10, 10}),
                                       truth(2, ObjectClass::kObstacle, {10, 0, 20, 10})};
  const std::vector<scene::SceneObject> dets = {object(7, ObjectClass::kObstacle, {0, 0, 20, 30})};
  const FrameMatch m = match_detections(gt, dets, MatchRule{});
  EXPECT_EQ(m.truth_detection[0], -1) << "IoU with the union box is 1/3";
  EXPECT_EQ(m.outcome[0], DetectionOutcome::kFalsePositive);
}

TEST(MatchDetections, DetectionsOfDontCareObjectsAreNeitherTrueNorFalse) {
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 10, 10}),
                                       truth(2, ObjectClass::kObstacle, {40, 40, 44, 44}, false)};
  const std::vector<scene::SceneObject> dets = {
      object(7, ObjectClass::kObstacle, {40, 40, 44, 44}),  // matches it
      object(8, ObjectClass::kObstacle, {41, 41, 60, 60}),  // best on it
      object(9, ObjectClass::kObstacle, {1, 1, 4, 4}),      // fragment of 1
      object(10, ObjectClass::kObstacle, {100, 0, 110, 10})};
  const FrameMatch m = match_detections(gt, dets, MatchRule{});
  EXPECT_EQ(m.outcome[0], DetectionOutcome::kDontCare);
  EXPECT_EQ(m.outcome[1], DetectionOutcome::kDontCare);
  EXPECT_EQ(m.outcome[2], DetectionOutcome::kFalsePositive) << "a fragment of a cared object";
  EXPECT_EQ(m.outcome[3], DetectionOutcome::kFalsePositive);
  EXPECT_EQ(m.truth_detection[0], -1);
}

TEST(MatchDetections, TheHoleRuleAcceptsADetectionMostlyInsideTheTruth) {
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kNegative, {0, 0, 100, 20})};
  const std::vector<scene::SceneObject> dets = {object(7, ObjectClass::kNegative, {10, 5, 30, 25})};
  EXPECT_EQ(match_detections(gt, dets, MatchRule{}).truth_detection[0], -1);
  const FrameMatch m = match_detections(gt, dets, negative_match_rule());
  EXPECT_EQ(m.truth_detection[0], 0) << "IoU 0.14 but 3/4 of the detection inside";
  EXPECT_EQ(m.outcome[0], DetectionOutcome::kTruePositive);
}

TEST(ObstacleScore, CountsByClassWallsHeadHeightAndDynamic) {
  std::vector<TruthObject> gt = {truth(1, ObjectClass::kWall, {0, 0, 10, 10}),
                                 truth(2, ObjectClass::kObstacle, {20, 0, 30, 10}),
                                 truth(3, ObjectClass::kObstacle, {40, 0, 50, 10}),
                                 truth(4, ObjectClass::kObstacle, {60, 0, 70, 10}, false)};
  gt[1].object.head_height = true;
  gt[2].object.head_height = true;
  gt[2].object.dynamic = true;
  std::vector<scene::SceneObject> dets = {
      object(11, ObjectClass::kObstacle, {0, 0, 10, 10}),  // wall as obstacle
      object(12, ObjectClass::kObstacle, {20, 0, 30, 10}),
      object(13, ObjectClass::kObstacle, {40, 0, 50, 10}), object(14, ObjectClass::kWall, {80, 0, 90, 10})};
  dets[1].head_height = true;
  dets[2].dynamic = true;
  ObstacleScore s;
  s.add(gt, dets, match_detections(gt, dets, MatchRule{}));
  EXPECT_EQ(s.all.truth, 3);
  EXPECT_EQ(s.all.recalled, 3);
  EXPECT_EQ(s.all.true_positive, 3);
  EXPECT_EQ(s.all.false_positive, 1);
  EXPECT_EQ(s.wall.truth, 1);
  EXPECT_EQ(s.wall.false_positive, 1) << "precision by the detection's class";
  EXPECT_EQ(s.obstacle.true_positive, 3);
  EXPECT_EQ(s.wall_class.k, 0);
  EXPECT_EQ(s.wall_class.n, 1);
  EXPECT_EQ(s.head_height.k, 1);
  EXPECT_EQ(s.head_height.n, 2);
  EXPECT_EQ(s.dynamic.k, 1);
  EXPECT_EQ(s.dynamic.n, 1);
}

TEST(IdentityTracker, CountsIdChangesExceptThroughMergedClusters) {
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 10, 10}),
                                       truth(2, ObjectClass::kObstacle, {10, 0, 20, 10})};
  IdentityTracker tracker;
  auto frame = [&](std::vector<scene::SceneObject> dets) {
    tracker.add(gt, dets, match_detections(gt, dets, MatchRule{}));
  };
  const Box a{0, 0, 10, 10}, b{10, 0, 20, 10}, both{0, 0, 21, 10};
  frame({object(5, ObjectClass::kObstacle, a), object(6, ObjectClass::kObstacle, b)});
  frame({object(5, ObjectClass::kObstacle, a)});                                        // 2 unmatched
  frame({object(5, ObjectClass::kObstacle, a), object(8, ObjectClass::kObstacle, b)});  // 2: 6 -> 8
  frame({object(9, ObjectClass::kObstacle, both)});                                     // merged cluster
  frame({object(4, ObjectClass::kObstacle, a), object(8, ObjectClass::kObstacle, b)});  // after a merge
  frame({object(3, ObjectClass::kObstacle, a), object(8, ObjectClass::kObstacle, b)});  // 1: 4 -> 3
  EXPECT_EQ(tracker.tracked_object_frames(), 11);
  EXPECT_EQ(tracker.switches(), 2);
  EXPECT_NEAR(tracker.switches_per_100(), 200.0 / 11.0, 1e-12);
}

TEST(IdentityTracker, AClusterMatchedOneToOneStillCountsItsOwnObjectsSwitches) {
  // The large crate's detection holds the small one beside it: the small one is recalled through
  // the cluster, the large one keeps its one-to-one match and a change of its id is a switch. The
  // small one is not tracked through its neighbour's detection: its own id, before and after, is
  // compared as across a frame it was missed in.
  const std::vector<TruthObject> gt = {truth(1, ObjectClass::kObstacle, {0, 0, 80, 100}),
                                       truth(2, ObjectClass::kObstacle, {80, 20, 100, 100})};
  IdentityTracker tracker;
  auto frame = [&](std::vector<scene::SceneObject> dets) {
    tracker.add(gt, dets, match_detections(gt, dets, MatchRule{}));
  };
  frame({object(5, ObjectClass::kObstacle, {0, 0, 80, 100}),
         object(6, ObjectClass::kObstacle, {80, 20, 100, 100})});
  frame({object(7, ObjectClass::kObstacle, {0, 0, 92, 100})});  // 1: 5 -> 7; 2 not tracked
  frame({object(7, ObjectClass::kObstacle, {0, 0, 80, 100}),
         object(8, ObjectClass::kObstacle, {80, 20, 100, 100})});
  EXPECT_EQ(tracker.tracked_object_frames(), 5);
  EXPECT_EQ(tracker.switches(), 2) << "1: 5 -> 7, 2: 6 -> 8 across the frame it was in 1's cluster";
}

TEST(NegativeScore, StrictRecallKeepsShallowPitsAndTheFirstDetectionDistance) {
  std::vector<TruthObject> gt = {truth(1, ObjectClass::kNegative, {0, 0, 10, 10}),
                                 truth(2, ObjectClass::kNegative, {20, 0, 30, 10})};
  gt[1].care = false;  // shallow, but with enough pixels
  NegativeScore s;
  gt[0].object.distance_m = 4.5;
  const std::vector<scene::SceneObject> none;
  s.add(gt, match_detections(gt, none, negative_match_rule()), 500);
  gt[0].object.distance_m = 4.0;
  const std::vector<scene::SceneObject> dets = {object(7, ObjectClass::kNegative, {0, 0, 10, 10}),
                                                object(8, ObjectClass::kNegative, {20, 0, 30, 10})};
  s.add(gt, match_detections(gt, dets, negative_match_rule()), 500);
  gt[0].object.distance_m = 3.5;
  s.add(gt, match_detections(gt, dets, negative_match_rule()), 500);
  EXPECT_EQ(s.counts.truth, 3);
  EXPECT_EQ(s.counts.recalled, 2);
  EXPECT_EQ(s.counts.true_positive, 2);
  EXPECT_EQ(s.counts.false_positive, 0) << "the shallow pit's detection is don't care";
  EXPECT_EQ(s.strict.n, 6);
  EXPECT_EQ(s.strict.k, 4);
  ASSERT_EQ(s.first_detection_m.size(), 1u);
  EXPECT_DOUBLE_EQ(s.first_detection_m.at(1), 4.0);
}

TEST(FreeSpace, SuccessNeedsAFreeAndNotTriviallyShortCorridor) {
  const scene::FreeSpace gt{0, 5.0, 1.2};
  EXPECT_TRUE(free_space_success(scene::FreeSpace{3, 4.0, 1.0}, gt, 3.8));
  EXPECT_FALSE(free_space_success(scene::FreeSpace{3, 4.0, 1.0}, gt, 3.6)) << "blocked before our depth";
  EXPECT_FALSE(free_space_success(scene::FreeSpace{3, 2.0, 1.0}, gt, 5.0)) << "less than half the true depth";
  EXPECT_TRUE(free_space_success(scene::FreeSpace{-20, 5.0, 1.0}, scene::FreeSpace{0, 2.0, 1.0}, 1.8))
      << "blocked at 1.8 m but the truth's best is 2 m";
  EXPECT_TRUE(free_space_success(std::nullopt, std::nullopt, 0));
  EXPECT_FALSE(free_space_success(std::nullopt, gt, 0));
  EXPECT_FALSE(free_space_success(gt, std::nullopt, 0));

  FreeSpaceScore s;
  s.add(scene::FreeSpace{3, 4.0, 1.0}, gt, 3.8);
  s.add(scene::FreeSpace{-5, 4.0, 1.0}, gt, 3.0);
  s.add(std::nullopt, std::nullopt, 0);
  EXPECT_EQ(s.success.k, 2);
  EXPECT_EQ(s.success.n, 3);
  EXPECT_DOUBLE_EQ(s.mean_abs_azimuth_error_deg(), 4.0);
}

TEST(DefaultMinPixels, ScalesWithTheImageArea) {
  EXPECT_EQ(default_min_pixels(1280, 720), 500);
  EXPECT_EQ(default_min_pixels(320, 180), 31);
  EXPECT_EQ(default_min_pixels(640, 360), 125);
}

}  // namespace
}  // namespace sov::eval
