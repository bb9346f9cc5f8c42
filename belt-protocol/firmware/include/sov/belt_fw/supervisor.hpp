// Link supervision (docs/belt-protocol.md, section 6): up while a valid SceneFrame or Heartbeat came
// within link_timeout_ms; then the "link lost" cue for kLinkLostCueMs, then silence, until the next
// valid message. No clock of its own: every call gets the caller's time in ms (wrapping is fine).
#pragma once

#include <cstdint>

namespace sov::belt::fw {

enum class LinkPhase : std::uint8_t {
  kWaiting = 0,  // since boot, nothing valid received yet: silent
  kUp,           // valid messages within link_timeout_ms
  kLostCue,      // link lost: playing the link-lost cue (the safe pattern)
  kSilent,       // link lost, cue over: silent, still listening
  kStopped,      // the host said Stopping: silent at once, no link-lost cue
};

/// \brief "waiting", "up", "lost", "silent", "stopped".
const char* to_string(LinkPhase p);

inline constexpr std::uint32_t kLinkLostCueMs = 1500;  // bounded duration of the link-lost cue

class LinkSupervisor {
 public:
  /// \brief A valid SceneFrame or Heartbeat at now_ms; `stopping` for a Heartbeat with host_state
  /// Stopping. Returns true when this message brought the link (back) up.
  bool on_valid(std::uint32_t now_ms, bool stopping);
  /// \brief Advances the timers; returns the phase in effect at now_ms.
  LinkPhase update(std::uint32_t now_ms);
  void set_timeout_ms(std::uint16_t ms) { timeout_ms_ = ms; }

  [[nodiscard]] LinkPhase phase() const { return phase_; }
  [[nodiscard]] std::uint32_t losses() const { return losses_; }
  /// \brief Time the link was declared lost (last valid message + timeout); meaningful after a loss.
  [[nodiscard]] std::uint32_t lost_at_ms() const { return lost_at_ms_; }

 private:
  LinkPhase phase_ = LinkPhase::kWaiting;
  std::uint16_t timeout_ms_ = 500;
  std::uint32_t last_valid_ms_ = 0;
  std::uint32_t lost_at_ms_ = 0;
  std::uint32_t losses_ = 0;
};

}  // namespace sov::belt::fw
