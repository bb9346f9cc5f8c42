// The object tracker on constructed candidates: the vote over the points that carried a label,
// the geometric match that weighs the boxes' sizes, a part of an object that keeps the object's
// box, and an object that keeps its box through a merge with a neighbour.

#include "object_tracker.h"

#include <gtest/gtest.h>

namespace sov::segmentation {
namespace {

const Eigen::Isometry3d kStill = Eigen::Isometry3d::Identity();

ObjectBox box(float x0, float y0, float z0, float x1, float y1, float z1) {
  return {Eigen::Vector3f(x0, y0, z0), Eigen::Vector3f(x1, y1, z1)};
}

TrackCandidate candidate(const ObjectBox& b, int points, bool wall = false) {
  TrackCandidate c;
  c.points = points;
  c.box = b;
  c.wall = wall;
  return c;
}

/// `happens` holds with the default configuration and not with `without` (the behaviour turned
/// off): the behaviour is what makes the difference.
template <class Run>
void expect_only_by_default(const Run& happens, const ObstacleConfig& without) {
  EXPECT_TRUE(happens(ObstacleConfig{}));
  EXPECT_FALSE(happens(without));
}

TEST(ObjectTracker, TheVoteCountsOnlyThePointsThatCouldCarryALabel) {
  // Two people at different depths merge into one region that fits a plane like a wall: most of
  // its points are re-created this frame (dynamic) and carry nothing; of those that were in the
  // previous frame, most carried the nearer person's id. Its box, deep and wide, overlaps the
  // person's by far less than the other kind needs.
  ObjectTracker tracker{ObstacleConfig{}};
  IdAllocator ids;
  const TrackCandidate person = candidate(box(-0.1f, -0.8f, 3.4f, 0.45f, 0.75f, 3.95f), 6000);
  const int id = tracker.assign({person}, kStill, ids).at(0);
  TrackCandidate merged = candidate(box(-0.1f, -0.95f, 3.35f, 1.25f, 0.75f, 4.95f), 9300, true);
  merged.carried = 2300;
  merged.previous_id = id;
  merged.previous_votes = 1500;  // 16 % of its points, 65 % of those that carried a label
  EXPECT_EQ(tracker.assign({merged}, kStill, ids).at(0), id);

  // A region whose points were mostly there before but carried no object's label (a wall coming
  // into the VOI behind a box it touches) does not take the box's id from the few that did.
  ObjectTracker other{ObstacleConfig{}};
  const TrackCandidate bin = candidate(box(1.2f, 0.6f, 3.0f, 1.7f, 1.6f, 3.5f), 800);
  const int bin_id = other.assign({bin}, kStill, ids).at(0);
  TrackCandidate wall = candidate(box(1.6f, -1.6f, 1.5f, 1.9f, 1.6f, 5.0f), 20000, true);
  wall.carried = 19000;
  wall.previous_id = bin_id;
  wall.previous_votes = 600;
  EXPECT_NE(other.assign({wall}, kStill, ids).at(0), bin_id);
}

TEST(ObjectTracker, WithoutOverlapTheNearestBoxIsTheOneOfTheSameSizeAndPlace) {
  // A person hidden behind another for two frames comes out beside where it was; a small
  // fragment (at the feet of the pair) was tracked too, its centre a little nearer the person's
  // new centre. Neither box overlaps the person's enough: the person's own track is the nearest
  // once the sizes count.
  ObjectTracker tracker{ObstacleConfig{}};
  IdAllocator ids;
  const TrackCandidate person = candidate(box(0.25f, -1.0f, 3.85f, 0.75f, 0.6f, 4.35f), 4000);
  const TrackCandidate fragment = candidate(box(-0.1f, -0.775f, 3.9f, 0.1f, -0.625f, 4.3f), 60);
  const auto first = tracker.assign({person, fragment}, kStill, ids);
  (void)tracker.assign({}, kStill, ids);
  (void)tracker.assign({}, kStill, ids);
  const TrackCandidate back = candidate(box(-0.3f, -1.0f, 3.85f, 0.2f, 0.6f, 4.35f), 4200);
  // Its centre is nearer the fragment's (0.50 m) than the person's last (0.55 m).
  ASSERT_LT((0.5f * (back.box.lo + back.box.hi) - 0.5f * (fragment.box.lo + fragment.box.hi)).norm(),
            (0.5f * (back.box.lo + back.box.hi) - 0.5f * (person.box.lo + person.box.hi)).norm());
  EXPECT_LT(box_iou_3d(back.box, fragment.box), 0.1f);
  EXPECT_EQ(tracker.assign({back}, kStill, ids).at(0), first[0]);
}

TEST(ObjectTracker, APartOfAnObjectKeepsTheObjectsBoxForItsReturn) {
  // A person walks behind a nearer one: for a frame only its legs are seen (a small region that
  // carries its labels and takes its id), then nothing, then the whole person again, carrying no
  // label (its points are re-created), a little to the side. Were the legs' box the person's, and
  // the legs' step its motion, the person would be looked for far from where it comes back.
  const TrackCandidate person = candidate(box(0.6f, -1.1f, 4.2f, 1.0f, 0.45f, 4.7f), 3000);
  TrackCandidate legs = candidate(box(0.68f, -0.9f, 4.2f, 1.2f, -0.66f, 4.8f), 210);
  const TrackCandidate back = candidate(box(0.2f, -0.9f, 3.9f, 0.64f, 0.2f, 4.5f), 2500);
  const auto run = [&](const ObstacleConfig& config) {
    ObjectTracker tracker{config};
    IdAllocator ids;
    const int id = tracker.assign({person}, kStill, ids).at(0);
    legs.previous_id = id;
    legs.carried = 77;
    legs.previous_votes = 72;
    EXPECT_EQ(tracker.assign({legs}, kStill, ids).at(0), id);
    (void)tracker.assign({}, kStill, ids);
    (void)tracker.assign({}, kStill, ids);
    return tracker.assign({back}, kStill, ids).at(0) == id;
  };
  EXPECT_TRUE(is_partial_view(legs.box, person.box, ObstacleConfig{}.track_partial_volume_share));
  // With no frame of a part allowed, the legs become the object, and the person a new one.
  ObstacleConfig no_parts;
  no_parts.track_max_partial_frames = 0;
  expect_only_by_default(run, no_parts);
}

TEST(ObjectTracker, AnObjectComingBackIntoViewAStripAtATimeIsMatchedByItsStrips) {
  // A wall turned out of view for three frames comes back a narrow strip at first (far nearer its
  // foot than its centre), then a wider one that carries too few of the strip's labels to vote:
  // both are parts of the wall's box, which the wall keeps while only its parts are seen.
  ObjectTracker tracker{ObstacleConfig{}};
  IdAllocator ids;
  const TrackCandidate wall = candidate(box(2.2f, -1.6f, 1.6f, 2.7f, 0.8f, 3.7f), 20000);
  const int id = tracker.assign({wall}, kStill, ids).at(0);
  for (int k = 0; k < 3; ++k) (void)tracker.assign({}, kStill, ids);
  TrackCandidate strip = candidate(box(2.32f, -0.83f, 2.73f, 2.42f, 0.73f, 3.63f), 100);
  strip.carried = 100;
  EXPECT_EQ(tracker.assign({strip}, kStill, ids).at(0), id);
  TrackCandidate wider = candidate(box(2.255f, -1.1f, 2.725f, 2.365f, 0.68f, 3.855f), 500);
  wider.carried = 500;
  wider.previous_id = id;
  wider.previous_votes = 96;
  // Neither near enough (centres 0.68 m apart) nor overlapping enough by IoU.
  EXPECT_LT(box_iou_3d(wider.box, wall.box), 0.1f);
  EXPECT_TRUE(is_partial_view(wider.box, wall.box, ObstacleConfig{}.track_partial_volume_share));
  EXPECT_EQ(tracker.assign({wider}, kStill, ids).at(0), id);
}

TEST(ObjectTracker, AnObjectThatMergedWithANeighbourGetsItsIdBackWhenTheRegionSplits) {
  // A branch, seen alone for two frames, joins the top of its trunk for two: the region carries the
  // branch's labels and takes its id. Then it splits: the trunk's part carries more of them (it
  // is larger) but the branch's part is where the branch was, and the branch keeps its id.
  const TrackCandidate branch = candidate(box(1.35f, -0.83f, 4.61f, 2.05f, -0.67f, 4.89f), 390);
  TrackCandidate merged = candidate(box(1.35f, -1.41f, 4.66f, 2.45f, -0.67f, 4.92f), 1400);
  TrackCandidate branch_part = candidate(box(1.2f, -0.8f, 4.6f, 1.8f, -0.64f, 4.9f), 213);
  TrackCandidate trunk_part = candidate(box(1.72f, -1.41f, 4.57f, 2.45f, -0.13f, 4.83f), 1915);
  const auto run = [&](const ObstacleConfig& config) {
    ObjectTracker tracker{config};
    IdAllocator ids;
    const int id = tracker.assign({branch}, kStill, ids).at(0);
    TrackCandidate again = branch;
    again.previous_id = id;
    again.carried = again.previous_votes = 300;
    EXPECT_EQ(tracker.assign({again}, kStill, ids).at(0), id);
    merged.previous_id = branch_part.previous_id = trunk_part.previous_id = id;
    merged.carried = 1350;
    merged.previous_votes = 900;
    EXPECT_EQ(tracker.assign({merged}, kStill, ids).at(0), id);
    EXPECT_EQ(tracker.assign({merged}, kStill, ids).at(0), id);
    branch_part.carried = 178;
    branch_part.previous_votes = 175;
    trunk_part.carried = 1868;
    trunk_part.previous_votes = 1117;
    const auto split = tracker.assign({trunk_part, branch_part}, kStill, ids);
    EXPECT_NE(split[0], split[1]);
    return split[1] == id;
  };
  EXPECT_TRUE(is_partial_view(branch.box, merged.box, ObstacleConfig{}.track_partial_volume_share));
  // An object that keeps no box through a merge is the merged region: its larger part takes the id.
  ObstacleConfig no_merges;
  no_merges.track_min_whole_frames = 1000;
  expect_only_by_default(run, no_merges);
}

TEST(ObjectTracker, ATrackOfOneFrameKeepsNoBoxThroughAMerge) {
  // A fragment of a person, tracked for one frame; the person, re-created (no labels), around it
  // takes its id. The person is the object now: next frame the person's region, with most of the
  // labels, keeps the id, not a crumb left where the fragment was.
  const TrackCandidate fragment = candidate(box(-0.1f, -0.7f, 3.9f, 0.12f, -0.55f, 4.3f), 67);
  const TrackCandidate person = candidate(box(-0.35f, -0.95f, 3.9f, 0.2f, 0.63f, 4.4f), 4700);
  TrackCandidate crumb = candidate(box(-0.08f, -0.68f, 3.92f, 0.1f, -0.57f, 4.25f), 80);
  const auto person_keeps_it = [&](const ObstacleConfig& config) {
    ObjectTracker tracker{config};
    IdAllocator ids;
    const int id = tracker.assign({fragment}, kStill, ids).at(0);
    EXPECT_EQ(tracker.assign({person}, kStill, ids).at(0), id);
    TrackCandidate person_again = person;
    person_again.previous_id = crumb.previous_id = id;
    person_again.carried = 1300;
    person_again.previous_votes = 1200;
    crumb.carried = crumb.previous_votes = 10;
    const auto next = tracker.assign({person_again, crumb}, kStill, ids);
    EXPECT_NE(next[0], next[1]);
    return next[0] == id;
  };
  // Were one frame enough, the fragment's box would be the object's, and the crumb its heir.
  ObstacleConfig one_frame;
  one_frame.track_min_whole_frames = 1;
  expect_only_by_default(person_keeps_it, one_frame);
}

TEST(ObjectTracker, APartIsSmallAndMostlyInside) {
  const ObjectBox whole = box(0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f);
  EXPECT_TRUE(is_partial_view(box(0.1f, 0.1f, 0.1f, 0.5f, 0.5f, 0.5f), whole, 0.25f));
  // Less than half of it outside is still a part; more is not.
  EXPECT_TRUE(is_partial_view(box(0.75f, 0.1f, 0.1f, 1.15f, 0.5f, 0.5f), whole, 0.25f));
  EXPECT_FALSE(is_partial_view(box(0.9f, 0.1f, 0.1f, 1.3f, 0.5f, 0.5f), whole, 0.25f));
  // As large as a quarter of it is no part.
  EXPECT_FALSE(is_partial_view(box(0.0f, 0.0f, 0.0f, 1.0f, 0.5f, 0.5f), whole, 0.25f));
  // Nor is the object moved.
  EXPECT_FALSE(is_partial_view(box(0.1f, 0.0f, 0.0f, 1.1f, 1.0f, 1.0f), whole, 0.25f));
}

TEST(ObjectTracker, TheBoxCornerDistanceIsTheCentresWhenTheSizesAgree) {
  const ObjectBox a = box(0.0f, 0.0f, 0.0f, 1.0f, 2.0f, 1.0f);
  const ObjectBox moved = box(0.3f, 0.4f, 0.0f, 1.3f, 2.4f, 1.0f);
  EXPECT_NEAR(box_corner_distance(a, moved), 0.5f, 1e-6f);
  // A box of the same centre and half the size.
  const ObjectBox half = box(0.25f, 0.5f, 0.25f, 0.75f, 1.5f, 0.75f);
  EXPECT_NEAR(box_corner_distance(a, half), 0.5f * Eigen::Vector3f(0.5f, 1.0f, 0.5f).norm(), 1e-6f);
}

}  // namespace
}  // namespace sov::segmentation
