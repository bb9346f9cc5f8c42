#include "sov/stage/stage.h"

#include <algorithm>
#include <cmath>

namespace sov::pipeline {

void StageStats::record(double ms, bool ok, bool overrun) {
  ++runs_;
  last_ms_ = ms;
  max_ms_ = std::max(max_ms_, ms);
  window_[next_] = ms;
  next_ = (next_ + 1) % kWindow;
  filled_ = std::min(filled_ + 1, kWindow);
  if (ok) {
    consecutive_failures_ = 0;
  } else {
    ++failures_;
    ++consecutive_failures_;
  }
  if (overrun) {
    ++overruns_;
    ++consecutive_overruns_;
  } else {
    consecutive_overruns_ = 0;
  }
}

double StageStats::percentile_ms(double p) const {
  if (filled_ == 0) return 0.0;
  std::array<double, kWindow> sorted = window_;
  auto end = sorted.begin() + static_cast<std::ptrdiff_t>(filled_);
  std::sort(sorted.begin(), end);
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(filled_ - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const auto hi = static_cast<std::size_t>(std::ceil(rank));
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (rank - static_cast<double>(lo));
}

void StageBase::account(double ms, bool ok) {
  const bool overrun = ms > budget_ms_;
  stats_.record(ms, ok, overrun);
  if (stats_.consecutive_failures() >= kFaultAfterFailures) {
    health_ = Health::kFault;
  } else if (!ok || overrun) {
    health_ = Health::kDegraded;
  } else {
    health_ = Health::kOk;
  }
}

}  // namespace sov::pipeline
