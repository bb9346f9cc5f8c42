#pragma once
// \brief Dense disparity (the paper's section 3.2 (1); the paper used ELAS).
//
// Design (chosen by measurement, see DisparityConfig): OpenCV's semi-global matcher (SGBM_3WAY) runs
// on the pair downscaled by 2 (INTER_AREA), with half the search range, its left-right consistency
// check (disp12_max_diff, in half-resolution pixels) and speckle removal. The half-resolution map
// (1/16 px steps, i.e. 1/8 px at full resolution) is brought back to the input resolution with a
// guided upsampling: of the 4 nearest half-resolution samples, the one whose grey value best matches
// the full-resolution pixel picks the surface, and the samples of that surface (within 1 half-res px)
// are blended bilinearly. So object edges follow the full-resolution image and no disparity of one
// surface is blended into another. Edges are still only as sharp as the matching resolution: within
// ~2-3 px of an object's edge either surface may be reported, and a near object is fattened by up to
// ~5 px into the band it occludes (the safe side for obstacle detection).
//
// Why: on 1280x720 this cuts the cost volume by 8 against a full-resolution match of the same depth
// range. Measured on the 2-core dev VM while it was idle (sov-bench-disparity --compare-full on 30
// frames of `sov-sim --scenario street`): median 27.8 ms (p95 32.7 ms) against 130 ms for the
// full-resolution SGBM_3WAY in the same run; process CPU time 47 ms against 223 ms (so on a loaded
// machine the wall time nears 47 ms). KITTI D1-all (2015/000000, 000001, 2012/000000, 000070):
// 7.14/4.84/1.57/6.33 % against 6.91/5.33/1.93/6.84 % at full resolution; simulated street D1
// 9.4 % against 17.6 %.
//
// Sub-pixel: SGBM's parabola fit is biased towards whole (half-resolution) pixels, up to ~0.5 px
// at full resolution on textured planes, and on weakly textured slanted surfaces SGBM_3WAY is biased
// low: its only vertical path runs top-down, so its smoothness term lags a disparity that grows down
// the rows (the ground ahead). Measured on 30 frames of `sov-sim --scenario street --seed 1`, full-
// and half-resolution SGBM alike: -0.15 / -0.3 px at 20-30 / 30-45 px true disparity; a vertically
// flipped pair turns it into +0.5 / +0.24 px. So every valid pixel gets one Lucas-Kanade step at the
// input resolution: both images blurred alike (refine_blur_sigma, so that the pixel noise does not
// inflate sum(g g) and shrink the step), the right image warped by the current disparity, the 1-D
// shift that best aligns it with the left image over a refine_window box (gradient: the mean of
// both images'), accepted where the box has texture and the step is at most refine_max_step_px: a
// correction only, the coarse match comes from SGM (a larger step means the window straddles an
// edge or the match is ambiguous; the pixel keeps its value).
// Measured on that street walk, signed median error (estimate - truth) by true disparity 10-20 /
// 20-30 / 30-45 / 45-70 / 70-130 px: -0.02/-0.13/-0.29/-0.41/+0.10 px with the former step (7 px
// box, no blur, texture >= 1: it took ~8 % of the pixels; steps <= 0.5 px), 0.00/-0.04/-0.13/-0.23/
// +0.03 px now. The 45-70 px residue is on objects, not the ground (which ends near 34 px). KITTI
// D1-all 7.37/5.08/1.62/6.37 % (was 7.14/4.84/1.57/6.33 %). Cost: +1 ms CPU per 1280x720 frame.
// Hole filling (safe for obstacle detection): only gaps along a row of at most fill_max_gap_px
// pixels whose two ends have disparities within fill_max_step_px of each other are filled, linearly
// between the two. A gap between a far background and a near object (an occlusion band, an edge)
// is never filled, so a far disparity can never be extended over a near object. All other invalid
// pixels stay invalid (<= 0): an invented depth could hide an obstacle.

#include <opencv2/calib3d.hpp>

#include "sov/stage/frames.h"
#include "sov/stage/stage.h"

namespace sov::pipeline {

struct DisparityConfig {
  /// Search range at the input resolution, a multiple of 16 (32 with half_resolution). 128 reaches
  /// 0.82 m on the device's rig (f*b = 105 px m) and 3 m on KITTI; a wider range costs time and,
  /// measured on KITTI, accuracy (more ambiguous matches).
  int num_disparities = 128;
  /// Match at half the input resolution and upsample (see the file comment). Measured on 1280x720
  /// frames, 2 cores: the full-resolution SGBM_3WAY with 128 disparities takes ~144 ms.
  bool half_resolution = true;
  /// Match the left border too: the left image is padded by the search range (border replicated) so
  /// the leftmost columns get disparities instead of a blind band as wide as the range.
  bool pad_left_border = true;
  int block_size = 5;        ///< odd, matching window side in (matching-resolution) pixels
  int p1 = 8;                ///< SGM small-step penalty, times block_size^2
  int p2 = 32;               ///< SGM large-step penalty, times block_size^2
  int uniqueness_ratio = 5;  ///< percent margin of the best cost over the second best
  int speckle_window = 100;  ///< matching-resolution pixels: smaller disconnected blobs are removed
  /// Disparity steps (matching-resolution px) inside one blob: 1 half-resolution px = the 2 px the
  /// full-resolution design used.
  int speckle_range = 1;
  int disp12_max_diff = 1;  ///< left-right consistency tolerance, matching-resolution pixels
  /// Clip of SGBM's x-gradient prefilter. Measured at half resolution (without the sub-pixel step),
  /// 31 against 63: KITTI D1-all
  /// 7.10/4.83/1.56/6.34 % against 7.21/5.28/1.59/6.16 % (2015/000000, 000001, 2012/000000,
  /// 000070), simulated street 9.41 % against 9.40 %.
  int pre_filter_cap = 31;
  bool three_way = true;  ///< SGBM_3WAY (3 directions, fast) instead of the 5-direction SGBM
  /// One full-resolution Lucas-Kanade sub-pixel step (see the file comment) over this box, pixels
  /// (0 = off).
  int refine_window = 11;
  /// Gaussian blur (sigma, pixels) of both images before the sub-pixel step: suppresses the pixel
  /// noise that otherwise shrinks the step on weak texture (see the file comment).
  float refine_blur_sigma = 1.0f;
  /// Least mean squared gradient over the box, (grey levels / px)^2 of the blurred images, for the step.
  float refine_min_texture = 0.02f;
  /// Largest accepted step, pixels: a larger one means the window straddles an edge or the match is
  /// ambiguous (the pixel keeps SGM's value).
  float refine_max_step_px = 1.0f;
  /// Texture filter: a matching-resolution pixel keeps its disparity only where the mean absolute
  /// horizontal Sobel response of the left image over a texture_window square reaches this (grey
  /// levels; 0 = off). SGM's smoothness carries a near object's disparity far into uniform sky and
  /// other textureless surfaces, where nothing was matched (a 10 cm trunk grew a 0.5 m halo that
  /// the fusion then confirmed). Measured on simulated head_height frame 10 (half resolution, 15 px
  /// window): sky median 1.37, ground within 5 m 1st percentile 1.81, objects 5th percentile 5.0.
  /// KITTI D1-all with 2.5 (9 px window) against off: 7.36/5.08/1.73/6.45 % against
  /// 7.37/5.08/1.62/6.37 %; 4 and more costs the weakly textured ground its disparity.
  float min_texture = 1.7f;
  int texture_window = 15;
  /// Hole filling along rows (see the file comment): longest gap filled, input pixels (0 = none) ...
  int fill_max_gap_px = 8;
  /// ... and the largest disparity difference between the gap's two ends, pixels.
  float fill_max_step_px = 1.0f;
};

/// Parameters of refine_subpixel (DisparityConfig's refine_* fields).
struct RefineParams {
  int window = 11;            ///< box side, pixels
  float blur_sigma = 1.0f;    ///< Gaussian blur of both images, pixels (0 = none)
  float min_texture = 0.02f;  ///< least mean squared gradient over the box, (grey levels / px)^2
  float max_step_px = 1.0f;   ///< largest accepted step, pixels
};

/// Work buffers of refine_subpixel, kept by the caller so that frames of one size reuse them.
struct RefineBuffers {
  cv::Mat left, right, left_smooth, right_smooth, products, sums;
};

class DisparityStage final : public Stage<RectifiedFrame, DisparityFrame> {
 public:
  DisparityStage(const DisparityConfig& config, double budget_ms);

  /// \brief The left image's disparity at the input resolution (CV_32F px, <= 0 = none); an error
  /// on empty, non-8-bit-grey or differently sized images.
  Result<DisparityFrame> process(const RectifiedFrame& in) override;
  /// Search range at the input resolution, pixels.
  int num_disparities() const { return num_disparities_; }

 private:
  int num_disparities_;    ///< at the input resolution
  int match_disparities_;  ///< at the matching resolution
  DisparityConfig config_;
  cv::Ptr<cv::StereoSGBM> sgbm_;
  cv::Mat small_left_, small_right_, padded_left_, padded_right_, raw_, match_disp_, texture_, texture_f_;
  RefineBuffers refine_;
};

// The helpers below check their arguments' types and sizes with CV_Assert (a programming error:
// cv::Exception); DisparityStage::process validates its input and returns errors instead.

/// \brief Upsamples a disparity map of the pair downscaled by 2 (CV_32F, in its own pixels, <= 0 =
/// none) to `guide_full`'s size, guided by the grey images at both resolutions (see the file
/// comment); the result is in full-resolution pixels (twice the input values).
cv::Mat upsample_disparity_x2(const cv::Mat& disparity_half, const cv::Mat& guide_half,
                              const cv::Mat& guide_full);

/// \brief One Lucas-Kanade step on the disparity (CV_32F, <= 0 = none) of a grey pair (see the
/// file comment), in place.
void refine_subpixel(cv::Mat& disparity, const cv::Mat& left_grey, const cv::Mat& right_grey,
                     const RefineParams& params, RefineBuffers& buf);

/// \brief Fills, in place, each gap of invalid (<= 0) pixels along a row of a CV_32F map that is at
/// most max_gap pixels long and whose two ends differ by at most max_step: linearly between the
/// ends. Other gaps (a border, a jump from far background to a near object) stay invalid.
void fill_small_row_gaps(cv::Mat& disparity, int max_gap, float max_step);

/// uint16 PNG encoding of FORMATS.md: disparity * 256, 0 where there is none.
cv::Mat encode_disparity_u16(const cv::Mat& disparity_f32);

}  // namespace sov::pipeline
