#pragma once
// \brief Metrics of a scene log (what segmentation found: ground, objects, free space) against the
// simulator's ground truth, all inside the volume of interest (VOI): the ground plane's error and
// pixel IoU, obstacle and negative-obstacle detection by bounding boxes (with the paper's allowance
// for deliberately merged clusters), identity switches, and the free direction. Pure functions on
// in-memory data; sov-eval-scene reads the files and prints the figures.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "sov/scene/scene_frame.h"
#include "sov/scene/volume_of_interest.h"

namespace sov::eval {

/// \brief CV_8U mask (255) of the pixels whose depth (CV_32F metres along z, <= 0 none) puts the
/// pixel centre's 3-D point inside the VOI above `ground` (the camera-frame plane).
cv::Mat ground_voi_mask(const cv::Mat& depth_m, double f_px, double cx, double cy,
                        const scene::GroundPlane& ground, const scene::VolumeOfInterest& voi = {});

/// \brief An image box [u0, u1) x [v0, v1] in pixel corners (u1 = last column + 1).
struct Box {
  double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  double area() const { return u1 > u0 && v1 > v0 ? (u1 - u0) * (v1 - v0) : 0.0; }
};
Box box_of(const scene::SceneObject& object);
double intersection_area(const Box& a, const Box& b);
double box_iou(const Box& a, const Box& b);
/// Share of a's area inside b (0 when a is empty).
double fraction_inside(const Box& a, const Box& b);
/// The smallest box around both (an empty box is ignored).
Box union_box(const Box& a, const Box& b);

/// \brief Pixels and bounding box of one label value (an object id) inside a mask.
struct LabelRegion {
  long long pixels = 0;
  Box box;
};
/// Per object label (1..kMaxObjectLabel) of `labels` (CV_16U, sov/scene/labels.h): its pixels inside
/// `mask` (CV_8U, non-zero) and their box. Ground and none are left out.
std::map<int, LabelRegion> label_regions(const cv::Mat& labels, const cv::Mat& mask);

/// \brief Intersection and union pixel counts.
struct PixelIou {
  long long intersection = 0, union_pixels = 0;
  double iou() const {
    return union_pixels ? static_cast<double>(intersection) / static_cast<double>(union_pixels) : 1.0;
  }
  void add(const PixelIou& o) {
    intersection += o.intersection;
    union_pixels += o.union_pixels;
  }
};
/// Ground pixels (kLabelGround) of `ours` vs `truth` (both CV_16U labels) inside `mask` (CV_8U).
PixelIou ground_pixel_iou(const cv::Mat& ours, const cv::Mat& truth, const cv::Mat& mask);

/// \brief Error of an estimated ground plane: the angle between the normals (deg) and the
/// difference of the camera's distance to the plane, |d / |n| - d_gt / |n_gt|| (m).
struct PlaneError {
  double angle_deg = 0;
  double height_m = 0;
};
PlaneError plane_error(const scene::GroundPlane& ours, const scene::GroundPlane& truth);

/// \brief A ground-truth object of a frame as the matching sees it: the objects.jsonl entry with
/// its bbox replaced by the box of its pixels inside the VOI.
struct TruthObject {
  scene::SceneObject object;  ///< bbox = the VOI pixels' box
  long long voi_pixels = 0;
  bool care = true;  ///< false: "don't care" (too few pixels, a pit too shallow): neither TP nor FN
};

/// The objects of `truth` (an objects.jsonl frame) of the given classes, with their VOI regions
/// (label_regions of the gt labels in the VOI mask); `care` when they have >= min_pixels. Objects
/// without a pixel in the VOI are left out.
std::vector<TruthObject> truth_objects(const scene::SceneFrame& truth,
                                       const std::map<int, LabelRegion>& regions,
                                       const std::vector<scene::ObjectClass>& classes, long long min_pixels);

/// \brief How detections match ground-truth boxes.
struct MatchRule {
  double min_iou = 0.5;  ///< one-to-one when IoU >= this ...
  /// ... or when this share of the detection's box lies inside the truth's (> 1: never)
  double min_detection_inside = 2.0;
  /// the paper's allowance for a deliberately merged cluster: a detection whose box holds >= 2 truth
  /// objects, each with >= merge_min_inside of its box inside, and whose IoU with their union box is
  /// >= min_iou, matches them all (one matched one-to-one: an obstacle, when one of them is unmatched)
  bool merge_allowance = true;
  double merge_min_inside = 0.5;
};

enum class DetectionOutcome { kTruePositive, kFalsePositive, kDontCare };

/// \brief The matching of one frame. A truth object's detection is the one-to-one match where there
/// is one, else the merged cluster that holds it.
struct FrameMatch {
  std::vector<int> truth_detection;       ///< per truth object: index of its detection, -1 none
  std::vector<bool> truth_merged;         ///< per truth object: matched through a merged cluster
  std::vector<DetectionOutcome> outcome;  ///< per detection
  std::vector<bool> detection_merged;     ///< per detection: a merged cluster (TP or don't care)
};

/// Greedy one-to-one matching by IoU (highest first; pairs the rule accepts), then the merge
/// allowance. Every truth object takes part (a detection of a "don't care" one is kDontCare); an
/// unmatched detection whose best overlap (max of IoU and the share of it inside) is with a
/// "don't care" truth object is kDontCare, else kFalsePositive.
FrameMatch match_detections(const std::vector<TruthObject>& truth,
                            const std::vector<scene::SceneObject>& detections, const MatchRule& rule);

/// \brief Detection counts of a class of truth objects (recall) and of detections (precision).
struct DetectionCounts {
  long long truth = 0, recalled = 0;                ///< cared truth objects, and of them matched
  long long true_positive = 0, false_positive = 0;  ///< detections
  long long merged = 0;                             ///< merged-cluster detections that are TPs
  long long recalled_by_merge = 0;                  ///< truth objects recalled only through one
  double recall() const { return truth ? static_cast<double>(recalled) / static_cast<double>(truth) : 1.0; }
  double precision() const {
    const long long n = true_positive + false_positive;
    return n ? static_cast<double>(true_positive) / static_cast<double>(n) : 1.0;
  }
  void add(const DetectionCounts& o);
};

/// \brief A share k of n (1 when n = 0).
struct Share {
  long long k = 0, n = 0;
  double value() const { return n ? static_cast<double>(k) / static_cast<double>(n) : 1.0; }
};

/// \brief The obstacle figures over frames (classes obstacle and wall).
struct ObstacleScore {
  DetectionCounts all, obstacle, wall;  ///< truth counts by the truth's class, detections by theirs
  Share wall_class;                     ///< matched truth walls whose detection has class wall
  Share head_height;  ///< cared truth head-height objects matched by a head_height detection
  Share dynamic;      ///< matched truth dynamic objects whose detection is dynamic
  void add(const std::vector<TruthObject>& truth, const std::vector<scene::SceneObject>& detections,
           const FrameMatch& match);
};

/// \brief Identity switches: per truth object, the id of its detection over the frames it is
/// matched in; a change between two such frames is a switch unless either is a merged cluster.
class IdentityTracker {
 public:
  void add(const std::vector<TruthObject>& truth, const std::vector<scene::SceneObject>& detections,
           const FrameMatch& match);
  long long switches() const { return switches_; }
  long long tracked_object_frames() const { return tracked_; }
  double switches_per_100() const {
    return tracked_ ? 100.0 * static_cast<double>(switches_) / static_cast<double>(tracked_) : 0.0;
  }

 private:
  struct Last {
    int detection_id = 0;
    bool merged = false;
  };
  std::map<int, Last> last_;  ///< by truth id
  long long switches_ = 0, tracked_ = 0;
};

/// \brief The negative-obstacle figures over frames. Truth objects that are "don't care" for being
/// too shallow still count in the strict recall (`strict`), those with too few pixels nowhere.
struct NegativeScore {
  DetectionCounts counts;  ///< recall over deep-enough negatives with enough pixels
  Share strict;            ///< recall over every negative with enough pixels
  /// per deep-enough negative detected at least once: distance_m of the truth in the first frame
  std::map<int, double> first_detection_m;
  std::map<int, bool> seen;  ///< every cared negative id, detected or not
  void add(const std::vector<TruthObject>& truth, const FrameMatch& match, long long min_pixels);
};

/// The rule for holes: IoU >= 0.3 or >= 0.5 of the detection's box inside the truth's, one-to-one.
MatchRule negative_match_rule();

/// \brief The free direction of a frame: success when ours is given, its true corridor depth (the
/// truth's free depth along our azimuth) >= min(our depth, true best depth) - 0.3 m and our depth
/// >= half the true best depth; or when neither is given.
bool free_space_success(const std::optional<scene::FreeSpace>& ours,
                        const std::optional<scene::FreeSpace>& truth, double true_depth_along_ours_m);

struct FreeSpaceScore {
  Share success;
  double sum_abs_azimuth_error_deg = 0;
  long long azimuth_frames = 0;  ///< frames with both directions
  double mean_abs_azimuth_error_deg() const {
    return azimuth_frames ? sum_abs_azimuth_error_deg / static_cast<double>(azimuth_frames) : 0.0;
  }
  void add(const std::optional<scene::FreeSpace>& ours, const std::optional<scene::FreeSpace>& truth,
           double true_depth_along_ours_m);
};

/// \brief A perfect segmentation's scene frame: the truth with each object's bbox replaced by the
/// box of its pixels inside the VOI (objects without any are dropped). For checking the scorer.
scene::SceneFrame truth_as_detections(const scene::SceneFrame& truth,
                                      const std::map<int, LabelRegion>& regions);

/// The default --min-pixels: 500 at 1280x720, scaled by the image area.
long long default_min_pixels(int width, int height);

}  // namespace sov::eval
