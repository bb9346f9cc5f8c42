#pragma once
// \brief The stage interface of the pipeline: a name, a time budget, typed input and output,
// timing and failure counters and a health flag. A StageRunner runs a stage on a frame, measures
// it and keeps its counters; stages themselves only compute.

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sov/common/health.h"
#include "sov/common/result.h"

namespace sov::pipeline {

/// \brief Timing and failure counters of one stage, with a window of recent durations.
class StageStats {
 public:
  static constexpr std::size_t kWindow = 256;  ///< recent durations kept for median and p95

  void record(double ms, bool ok, bool overrun);

  std::uint64_t runs() const { return runs_; }
  std::uint64_t failures() const { return failures_; }
  std::uint64_t overruns() const { return overruns_; }
  std::uint32_t consecutive_failures() const { return consecutive_failures_; }
  std::uint32_t consecutive_overruns() const { return consecutive_overruns_; }
  double last_ms() const { return last_ms_; }
  double max_ms() const { return max_ms_; }
  /// Percentile (0..100) of the recent window, 0 when the stage has not run.
  double percentile_ms(double p) const;

 private:
  std::array<double, kWindow> window_{};
  std::size_t filled_ = 0;
  std::size_t next_ = 0;
  std::uint64_t runs_ = 0, failures_ = 0, overruns_ = 0;
  std::uint32_t consecutive_failures_ = 0, consecutive_overruns_ = 0;
  double last_ms_ = 0, max_ms_ = 0;
};

/// \brief What every stage has, whatever its types.
class StageBase {
 public:
  StageBase(std::string name, double budget_ms) : name_(std::move(name)), budget_ms_(budget_ms) {}
  virtual ~StageBase() = default;
  StageBase(const StageBase&) = delete;
  StageBase& operator=(const StageBase&) = delete;

  const std::string& name() const { return name_; }
  double budget_ms() const { return budget_ms_; }
  const StageStats& stats() const { return stats_; }
  /// ok; degraded after an overrun or a failure on the last frame; fault after
  /// kFaultAfterFailures consecutive failures.
  Health health() const { return health_; }

  static constexpr std::uint32_t kFaultAfterFailures = 3;

 private:
  friend class StageRunner;
  void account(double ms, bool ok);

  std::string name_;
  double budget_ms_;
  StageStats stats_;
  Health health_ = Health::kOk;
};

/// \brief A stage from In to Out. process() must not throw; it returns an Error instead.
template <typename In, typename Out>
class Stage : public StageBase {
 public:
  using Input = In;
  using Output = Out;
  using StageBase::StageBase;
  virtual Result<Out> process(const In& in) = 0;
};

/// \brief Per-frame timings of the stages that ran, in order, and the frame's health.
struct FrameTimings {
  std::vector<std::pair<std::string, double>> stages_ms;
  Health health = Health::kOk;
};

/// \brief Runs stages, measuring every run against the stage's budget.
class StageRunner {
 public:
  template <typename In, typename Out>
  Result<Out> run(Stage<In, Out>& stage, const In& in, FrameTimings& timings) {
    const auto start = std::chrono::steady_clock::now();
    Result<Out> out = stage.process(in);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    stage.account(ms, out.ok());
    timings.stages_ms.emplace_back(stage.name(), ms);
    timings.health =
        worst(timings.health,
              out.ok() ? (ms > stage.budget_ms() ? Health::kDegraded : Health::kOk) : Health::kFault);
    return out;
  }
};

}  // namespace sov::pipeline
