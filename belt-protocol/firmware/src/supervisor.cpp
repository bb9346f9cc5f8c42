#include "sov/belt_fw/supervisor.hpp"

namespace sov::belt::fw {

const char* to_string(LinkPhase p) {
  switch (p) {
    case LinkPhase::kWaiting: return "waiting";
    case LinkPhase::kUp: return "up";
    case LinkPhase::kLostCue: return "lost";
    case LinkPhase::kSilent: return "silent";
    case LinkPhase::kStopped: return "stopped";
  }
  return "?";
}

bool LinkSupervisor::on_valid(std::uint32_t now_ms, bool stopping) {
  last_valid_ms_ = now_ms;
  if (stopping) {
    phase_ = LinkPhase::kStopped;
    return false;
  }
  const bool came_up = phase_ != LinkPhase::kUp;
  phase_ = LinkPhase::kUp;
  return came_up;
}

LinkPhase LinkSupervisor::update(std::uint32_t now_ms) {
  if (phase_ == LinkPhase::kUp && now_ms - last_valid_ms_ >= timeout_ms_) {
    phase_ = LinkPhase::kLostCue;
    lost_at_ms_ = last_valid_ms_ + timeout_ms_;
    ++losses_;
  }
  if (phase_ == LinkPhase::kLostCue && now_ms - lost_at_ms_ >= kLinkLostCueMs) phase_ = LinkPhase::kSilent;
  return phase_;
}

}  // namespace sov::belt::fw
