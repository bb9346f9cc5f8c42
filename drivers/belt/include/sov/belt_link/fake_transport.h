#pragma once
// \brief An in-memory Transport for unit tests of the belt link's users: it records every frame
// sent, lets the test inject frames from the "belt", force link state changes and make sends fail.

#include "sov/belt_link/frame_queue.h"
#include "sov/belt_link/transport.h"

namespace sov::belt_link {

class FakeTransport final : public Transport {
 public:
  explicit FakeTransport(const TransportConfig& config = {}) : config_(config) {}

  [[nodiscard]] std::string describe() const override { return "fake"; }
  /// kClosed or (once the backoff passed) kBackoff -> kUp, unless set_available(false).
  void service(Clock::time_point now) override;
  Status send(std::span<const std::uint8_t> frame, Clock::time_point now) override;
  std::optional<std::vector<std::uint8_t>> receive() override;
  [[nodiscard]] LinkState state() const override { return state_; }
  [[nodiscard]] const TransportCounters& counters() const override { return counters_; }

  // ---- test controls ----
  /// \brief Frames the "belt" sends: a CRC-valid frame is queued for receive(), anything else is
  /// counted in rx_bad_frames / rx_discarded_bytes and dropped, as a real backend would.
  void inject(std::span<const std::uint8_t> frame);
  /// \brief Whether service() may bring the link up (false: every open fails).
  void set_available(bool available) { available_ = available; }
  /// \brief Drops an up link (device unplugged, bus-off): kUp -> kBackoff, counted in link_losses.
  void drop_link(Clock::time_point now);
  /// \brief The next n sends fail with `code` (kTimeout or kIo) and are counted as a real backend
  /// counts them.
  void fail_next_sends(std::uint32_t n, ErrorCode code = ErrorCode::kTimeout);

  /// Every frame sent successfully, in order.
  [[nodiscard]] const std::vector<std::vector<std::uint8_t>>& sent() const { return sent_; }
  void clear_sent() { sent_.clear(); }

 private:
  TransportConfig config_;
  TransportCounters counters_;
  LinkState state_ = LinkState::kClosed;
  Clock::time_point retry_at_{};
  bool available_ = true;
  std::uint32_t failing_sends_ = 0;
  ErrorCode fail_code_ = ErrorCode::kTimeout;
  std::vector<std::vector<std::uint8_t>> sent_;
  FrameQueue rx_;
};

}  // namespace sov::belt_link
