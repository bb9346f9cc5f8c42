#pragma once
// The ground plane of a frame from its disparity map: a V-disparity histogram whose rows follow
// the horizon given by the gravity direction (or the tracked plane), so head roll and pitch leave
// the ground a straight line through it; the line is found by voting, refined by least squares on
// the pixels within the inlier distance, and tracked: a plane that jumps from the prediction (the
// last plane moved by the camera's motion) is rejected and the prediction kept.

#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "context.h"
#include "sov/segmentation/segmentation_config.h"
#include "sov/stage/frames.h"

namespace sov::segmentation {

/// \brief How the plane of a frame was decided.
enum class GroundSource { kNone, kMeasured, kPredicted };

struct GroundEstimate {
  std::optional<GroundModel> plane;
  GroundSource source = GroundSource::kNone;
  int inliers = 0;        ///< pixels of the histogram grid within inlier_m of the measured plane
  bool rejected = false;  ///< a measurement was made and failed the tracking checks
};

/// A grid pixel of the fit: its ray r = ((u - cx) / f, (v - cy) / f, 1), its disparity, its point
/// X = r * fb / disparity and its histogram row q = n0 . r (computed once: every refinement pass
/// reads X, the histogram's range and rows read q).
struct GroundSample {
  /// Left uninitialised: the fit writes every one it sizes (a zeroed vector of some 50k would be
  /// 3.5 MB cleared a frame for nothing).
  GroundSample() {}  // NOLINT(modernize-use-equals-default): = default would zero them in resize(n)
  GroundSample(const Eigen::Vector3d& r_, double disparity_, const Eigen::Vector3d& X_, double q_)
      : r(r_), disparity(disparity_), X(X_), q(q_) {}
  Eigen::Vector3d r;
  double disparity;
  Eigen::Vector3d X;
  double q;
};

/// \brief The fit's buffers, kept from frame to frame by whoever fits every frame (GroundTracker):
/// a frame's samples (some 3.5 MB at 1280x720) and V-disparity histogram (some 2 MB) then reuse the
/// pages of the last frame's instead of new memory, whose first touch page-faults in the middle of
/// the frame (the cold start's frames spent most of their fit there). Only their memory is kept:
/// every fit rewrites what it reads.
struct GroundFitBuffers {
  std::vector<GroundSample> samples;
  std::vector<int> hist;  ///< the histogram's bins, rows one after the other
  std::vector<int> row_count, used_rows, scores;
  std::vector<double> hs, cs;
};

/// \brief Fits the plane of one disparity map (no tracking): the line of the gravity-aligned
/// V-disparity, then least squares. `up_prior` (unit, camera frame) sets the histogram's rows;
/// `narrow` says it is trustworthy (gravity or tracking), so only lines near it are searched.
std::optional<GroundModel> fit_ground_plane(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g,
                                            const Eigen::Vector3d& up_prior, bool narrow,
                                            const GroundConfig& config, int* inliers,
                                            GroundFitBuffers* buffers = nullptr);

class GroundTracker {
 public:
  explicit GroundTracker(const GroundConfig& config) : config_(config) {}

  /// One frame: `down_cam` is gravity in the camera frame (unit) when known.
  /// Sizes the fit's grid samples for disparity maps of `size` and writes them once (their pages
  /// are then mapped before the first frame), leaving them empty.
  void touch_buffers(const cv::Size& size);

  GroundEstimate update(const cv::Mat& disparity, const pipeline::RectifiedGeometry& g,
                        const std::optional<Eigen::Vector3d>& down_cam, const Eigen::Isometry3d& T_curr_prev,
                        double motion_confidence);

 private:
  GroundConfig config_;
  GroundFitBuffers buffers_;
  std::optional<GroundModel> last_;
  int predicted_frames_ = 0;
};

}  // namespace sov::segmentation
