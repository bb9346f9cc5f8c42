#pragma once
// \brief The fusion of each frame's depth into a global point model kept in the current camera
// frame, with confidence and soft reset (the paper's section 3.2 (3)), and the estimation of
// dynamic objects from colour consistency and superpixels (section 3.2 (4)). Per frame the pipeline
// runs DynamicsStage, then FusionStage; both share one GlobalModel.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sov/common/time.h"
#include "sov/fusion/fusion_config.h"
#include "sov/stage/frames.h"
#include "sov/stage/stage.h"

namespace sov::fusion {

/// \brief What both stages read of a frame.
struct FusionInput {
  const pipeline::RectifiedFrame* frame = nullptr;      ///< left_grey and geometry are used
  const pipeline::DisparityFrame* disparity = nullptr;  ///< CV_32F px at the frame's size, <= 0 none
  const pipeline::MotionEstimate* motion = nullptr;     ///< T_curr_prev; null or kNone on frame 0
};

/// \brief The dynamic pixels of a frame: every pixel of a superpixel voted dynamic.
struct DynamicMap {
  TimestampNs t = 0;
  std::int64_t index = 0;
  cv::Mat dynamic;  ///< CV_8U, 255 = dynamic, 0 = static
  int superpixels = 0;
  int dynamic_superpixels = 0;
  /// CV_32S superpixel labels 0..superpixels-1 at the input size / superpixel_scale: input pixel
  /// (u, v) has the label at (v / superpixel_scale, u / superpixel_scale). Segmentation refines
  /// the ground and the objects over the same superpixels.
  cv::Mat superpixel_labels;
  int superpixel_scale = 1;
};

/// \brief One point of the segmentation set (confident static points and dynamic points).
struct SegmentationPoint {
  Eigen::Vector3f p_cam;  ///< current camera frame, metres
  float confidence = 0;   ///< frames tracked
  bool dynamic = false;
  cv::Point2i pixel;  ///< its projection in the current left image
  /// Its projection in the previous frame's left image (input pixels), (-1, -1) for a point
  /// created this frame: lets a consumer carry per-point labels from frame to frame.
  cv::Point2f pixel_prev{-1, -1};
};

/// \brief The fused model after a frame.
struct FusedFrame {
  TimestampNs t = 0;
  std::int64_t index = 0;
  /// CV_32F: confident (>= min confidence) model points re-projected into the current left image
  /// (z-buffer nearest), depth along z in metres, 0 none.
  cv::Mat depth_m;
  std::vector<SegmentationPoint> points;  ///< the segmentation set
  std::size_t model_points = 0, confident_points = 0, dynamic_points = 0;
  bool model_reset = false;  ///< the motion was not trusted: this frame started a new model
};

class GlobalModel;

/// \brief Marks the dynamic pixels of a frame (name "dynamics"). Moves the shared model into the
/// frame and builds the fusion map, so it must run before FusionStage on the same frame.
class DynamicsStage final : public pipeline::Stage<FusionInput, DynamicMap> {
 public:
  DynamicsStage(std::shared_ptr<GlobalModel> model, double budget_ms);
  ~DynamicsStage() override;
  Result<DynamicMap> process(const FusionInput& in) override;
  /// CV_8U of the last frame at the model's size (GlobalModel::model_size), for diagnostics: 255
  /// where a measurement was a dynamic candidate before the superpixel vote.
  const cv::Mat& candidates() const;

 private:
  struct Impl;
  std::shared_ptr<GlobalModel> model_;
  std::unique_ptr<Impl> impl_;
};

/// \brief The input of FusionStage: the frame and the dynamics of the same frame (null: every
/// measurement is taken as static).
struct FusionStageInput {
  FusionInput in;
  const DynamicMap* dynamics = nullptr;
};

/// \brief Fuses a frame into the shared model (name "fusion").
class FusionStage final : public pipeline::Stage<FusionStageInput, FusedFrame> {
 public:
  FusionStage(std::shared_ptr<GlobalModel> model, double budget_ms);
  Result<FusedFrame> process(const FusionStageInput& in) override;
  const GlobalModel& model() const { return *model_; }

 private:
  std::shared_ptr<GlobalModel> model_;
};

/// \brief The two stages, sharing one model.
struct FusionStages {
  std::unique_ptr<DynamicsStage> dynamics;
  std::unique_ptr<FusionStage> fusion;
};

/// \brief Builds both stages around a new GlobalModel with this configuration.
FusionStages make_fusion_stages(const FusionConfig& config, double dynamics_budget_ms,
                                double fusion_budget_ms);

}  // namespace sov::fusion
