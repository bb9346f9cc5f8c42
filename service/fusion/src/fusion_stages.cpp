#include "sov/fusion/fusion_stages.h"

#include "dynamics.h"
#include "sov/fusion/global_model.h"

namespace sov::fusion {

struct DynamicsStage::Impl {
  explicit Impl(const FusionConfig& config) : estimator(config) {}
  DynamicsEstimator estimator;
};

DynamicsStage::DynamicsStage(std::shared_ptr<GlobalModel> model, double budget_ms)
    : Stage("dynamics", budget_ms),
      model_(std::move(model)),
      impl_(std::make_unique<Impl>(model_->config())) {}

DynamicsStage::~DynamicsStage() = default;

Result<DynamicMap> DynamicsStage::process(const FusionInput& in) {
  if (auto s = model_->predict(in); !s) return s.error();
  return impl_->estimator.estimate(*model_, in);
}

const cv::Mat& DynamicsStage::candidates() const {
  return impl_->estimator.candidates();
}

FusionStage::FusionStage(std::shared_ptr<GlobalModel> model, double budget_ms)
    : Stage("fusion", budget_ms), model_(std::move(model)) {}

Result<FusedFrame> FusionStage::process(const FusionStageInput& in) {
  // Without the dynamics stage (or when it failed) the model is moved here, and every
  // measurement is taken as static.
  if (auto s = model_->predict(in.in); !s) return s.error();
  static const cv::Mat kNoDynamics;
  if (in.dynamics != nullptr && in.in.frame != nullptr && in.dynamics->index != in.in.frame->index) {
    return make_error(ErrorCode::kInvalidInput, "fusion: the dynamic map is of another frame");
  }
  return model_->fuse(in.in, in.dynamics != nullptr ? in.dynamics->dynamic : kNoDynamics);
}

FusionStages make_fusion_stages(const FusionConfig& config, double dynamics_budget_ms,
                                double fusion_budget_ms) {
  auto model = std::make_shared<GlobalModel>(config);
  FusionStages stages;
  stages.dynamics = std::make_unique<DynamicsStage>(model, dynamics_budget_ms);
  stages.fusion = std::make_unique<FusionStage>(model, fusion_budget_ms);
  return stages;
}

}  // namespace sov::fusion
