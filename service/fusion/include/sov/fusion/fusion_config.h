#pragma once
// \brief Parameters of the point-cloud fusion and of the dynamics estimation (the paper's section
// 3.2 (3) and (4); its values are the defaults).

#include <cstdint>

namespace sov::fusion {

/// \brief The volume of interest: a box in the current camera frame (x right, y down, z forward,
/// metres) written as the paper's [left, right; up, down; front, back] distances from the camera.
/// The defaults cover the simulator's VOI (0-5 m ahead, +-2.5 m sideways, from 2.2 m above to 2 m
/// below the ground with the camera ~1.6 m up and pitched 10-15 deg down).
struct VolumeOfInterest {
  float left_m = 2.5f;   ///< x >= -left_m
  float right_m = 2.5f;  ///< x <= right_m
  float up_m = 2.0f;     ///< y >= -up_m
  float down_m = 3.6f;   ///< y <= down_m
  float front_m = 5.0f;  ///< z <= front_m
  float back_m = 0.0f;   ///< z >= -back_m (points behind the camera cannot be re-observed)

  bool contains(float x, float y, float z) const {
    return x >= -left_m && x <= right_m && y >= -up_m && y <= down_m && z <= front_m && z >= -back_m;
  }
};

/// \brief Every parameter of the two stages.
struct FusionConfig {
  VolumeOfInterest voi;
  /// The model and its fusion map are kept at the input resolution divided by this (1 or 2): at 2
  /// one point stands for a 2x2 pixel block (4x fewer points to move, project and merge), measured
  /// by the block's mean disparity; the outputs (fused depth, dynamic map) stay at input size.
  int model_downscale = 2;
  /// A 2x2 block whose valid disparities spread more than this (px at input resolution) straddles
  /// a depth edge, where stereo mixes foreground and background: it gives no measurement.
  float max_block_spread_px = 1.0f;
  /// Model point and measurement fuse when closer than this (the paper: 0.20 m, the depth accuracy
  /// of its rig at 5 m).
  float merge_distance_m = 0.20f;
  /// ... or this many pixels of disparity where that is more: beyond ~3 m (f*b = 105 px m) the
  /// stereo error of one frame exceeds 0.20 m, and two measurements of one point would not fuse.
  float merge_disparity_px = 1.0f;
  /// ... and when the colour difference map (the previous image remapped through the flow the
  /// model predicts, against the current one) is below this on the pixel (0..255 grey levels; the
  /// simulator's sensor noise is 0.8, a depth error shifts the remap and costs a few more).
  float merge_grey_levels = 4.0f;
  /// A static point tracked at least twice is kept when the measurement on its pixel disagrees on
  /// a static pixel (a stereo outlier), and replaced by the measurement when that happens this many
  /// frames in a row (a ghost the camera sees through, or something new in front of it).
  std::uint8_t max_misses = 2;
  /// Frames a point must be tracked before it counts (the paper: 5).
  std::uint16_t min_confidence = 5;
  /// A point that has not reached min_confidence this many frames after it was created is dropped
  /// (the paper's soft reset: 10).
  std::uint16_t confirm_within_frames = 10;
  /// The position is the mean of the fused measurements; after this many it becomes a running
  /// average of the last ~this many, so a slowly drifting motion estimate cannot freeze a point.
  std::uint16_t max_mean_weight = 30;
  /// A point off the fusion map (out of the image, hidden behind a nearer point, or beaten to its
  /// pixel by a better tracked point of the same surface) is kept this many frames, then dropped:
  /// it cannot be tracked while off the map.
  std::uint16_t max_unseen_frames = 5;
  /// Hard cap on model points, as a multiple of the image's pixel count (the fusion map keeps at
  /// most one point per pixel in view; the rest are recently unseen points).
  float capacity_per_pixel = 1.25f;
  /// Measurements nearer than this are ignored (the disparity range's end is ~0.8 m on the rig).
  float min_depth_m = 0.3f;
  /// A motion estimate below this confidence (or MotionSource::kNone after the first frame) is not
  /// trusted: the model is reset instead of being moved by it (the frame starts a new model).
  double min_motion_confidence = 0.3;

  // Dynamics (section 3.2 (4)).
  /// A failed fusion counts as a dynamic measurement when the colour difference map (previous
  /// image remapped through the model's predicted flow, against the current image) exceeds this.
  float dynamic_grey_levels = 4.0f;
  int max_superpixels = 500;  ///< the paper: 500 a frame
  float dynamic_vote = 0.5f;  ///< a superpixel is dynamic when >= this share of its points are
  /// Superpixels are computed on the image downscaled to this width. 160 against 320 on
  /// people_crossing seed 1 (sov-eval-fusion): recall 93.7 against 93.8 %, false positives 1.01
  /// against 1.26 %, a quarter of the time (SLIC was ~5 ms of the 1280x720 frame).
  int superpixel_max_width = 160;
  int superpixel_iterations = 4;      ///< SLIC iterations
  float superpixel_compactness = 30;  ///< grey levels that weigh as much as one grid step of distance
  /// Disparity (px at input resolution) that weighs as much as one grey level in the superpixel
  /// distance: depth edges separate superpixels even where the grey levels are alike.
  float superpixel_disparity_weight = 10.0f;
};

}  // namespace sov::fusion
