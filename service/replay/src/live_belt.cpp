#include "live_belt.h"

#include <thread>

#include "sov/belt_link/factory.h"

namespace sov::replay {

Result<std::unique_ptr<LiveBelt>> LiveBelt::open(const std::string& spec) {
  auto transport = belt_link::make_transport(spec);
  if (!transport) return transport.error();
  return std::unique_ptr<LiveBelt>(
      new LiveBelt(std::make_unique<belt_output::BeltLink>(std::move(*transport))));
}

void LiveBelt::pace(TimestampNs t) {
  if (!origin_) {
    origin_.emplace(t, belt_output::Clock::now());
    return;
  }
  std::this_thread::sleep_until(origin_->second + std::chrono::nanoseconds(t - origin_->first));
}

void LiveBelt::offer(const scene::SceneFrame& scene, belt_output::Clock::time_point capture) {
  runner_.offer(encoder_.encode(scene), capture);
}

std::string LiveBelt::finish() {
  runner_.stop();
  return runner_.status();
}

}  // namespace sov::replay
