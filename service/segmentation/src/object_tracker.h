#pragma once
// Stable object identifiers across frames. A region keeps the previous id most of its points
// carried (their label in the previous frame's label image, read at pixel_prev) when at least
// id_vote of its points that were in that image had it (points created this frame carry nothing)
// and no region with more points carrying it took it this frame; otherwise the id of a previous
// object of the same kind (wall or not), moved by the camera's motion and its own, whose 3-D box
// overlaps its box or, nearest by the boxes' corners, whose centre is near (people: their dynamic
// points are re-created every frame and carry no previous label), or of the other kind whose box
// overlaps it by a 3-D IoU of at least 0.3 (a class that flips for a frame: two people side by side,
// merged, fit a plane like a wall); otherwise a new id. A region that is only a part of the object
// whose id it takes leaves the object its box for a while (is_partial_view), and so does one that
// holds the object as such a part (a merge with a neighbour): when it splits, the part nearest the
// object's box takes its id.

#include <vector>

#include <Eigen/Geometry>

#include "context.h"
#include "object_properties.h"
#include "sov/segmentation/segmentation_config.h"

namespace sov::segmentation {

/// \brief A region of this frame as the tracker sees it.
struct TrackCandidate {
  int points = 0;
  int previous_id = 0;     ///< the dominant previous object label among its points, 0 none
  int previous_votes = 0;  ///< its points that carried previous_id
  /// Its points that were in the previous frame's label image, each carrying a label (an object's,
  /// or none): points created this frame (a person's, re-created every frame) carry nothing and do
  /// not count against the vote.
  int carried = 0;
  ObjectBox box;      ///< camera frame, this frame
  bool wall = false;  ///< a wall matches only a wall, an obstacle only an obstacle
};

class ObjectTracker {
 public:
  explicit ObjectTracker(const ObstacleConfig& config) : config_(config) {}
  /// One id per candidate; remembers the candidates as this frame's objects.
  std::vector<int> assign(const std::vector<TrackCandidate>& candidates, const Eigen::Isometry3d& T_curr_prev,
                          IdAllocator& ids);
  /// After assign(): whether the object `id` was tracked before this frame (not a new id of it).
  bool seen_before(int id) const;

 private:
  struct Track {
    int id = 0;
    ObjectBox box;
    int missed = 0;  ///< frames since it was last detected
    bool wall = false;
    /// Its own motion a frame in the camera frame (a person crossing), smoothed.
    Eigen::Vector3f velocity = Eigen::Vector3f::Zero();
    int partial_views = 0;  ///< frames in a row it was matched only by a part of it (box kept)
    int merged_views = 0;   ///< frames in a row it was matched by a region holding it (box kept)
    int whole_views = 1;    ///< frames it was matched by a region of its own size
  };
  ObstacleConfig config_;
  std::vector<Track> tracks_;
  std::vector<int> new_ids_;  ///< the ids the last assign() drew
};

/// IoU of two axis-aligned 3-D boxes.
float box_iou_3d(const ObjectBox& a, const ObjectBox& b);

/// The mean of the distances between the boxes' low corners and between their high corners (m):
/// the centres' distance when they have the same size, more when their sizes differ (a person
/// and a fragment of a person's feet whose centres happen to be as near).
float box_corner_distance(const ObjectBox& a, const ObjectBox& b);

/// Whether `part` is a part of `whole`: less than max_volume_share of its volume, and at least
/// half of it inside it.
bool is_partial_view(const ObjectBox& part, const ObjectBox& whole, float max_volume_share);

}  // namespace sov::segmentation
