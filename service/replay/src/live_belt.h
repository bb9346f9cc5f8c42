#pragma once
// `sovd replay --belt SPEC`: the replay drives a real belt (or sov-belt-sim) live. Frames are paced to
// the recording's timestamps (the belt sees the walk at its own speed); each frame's scene is encoded
// and offered to a BeltLink on its own thread (LinkRunner), with the wall-clock time the frame
// entered the pipeline as its capture time, so a pipeline slower than 200 ms a frame gets its scenes
// dropped as stale, as on the device, while the heartbeats keep the belt's supervision satisfied.

#include <memory>
#include <optional>
#include <string>

#include "sov/belt_output/link_runner.h"
#include "sov/belt_output/scene_encoder.h"
#include "sov/common/result.h"
#include "sov/scene/scene_frame.h"

namespace sov::replay {

class LiveBelt {
 public:
  /// kInvalidInput for a malformed spec; the device is opened by the link thread (with backoff).
  static Result<std::unique_ptr<LiveBelt>> open(const std::string& spec);

  /// Sleeps until the wall-clock time of recording time `t` (the first call sets the origin).
  void pace(TimestampNs t);
  void offer(const scene::SceneFrame& scene, belt_output::Clock::time_point capture);
  /// Stops the link (a Stopping heartbeat) and returns its final status.
  std::string finish();

 private:
  explicit LiveBelt(std::unique_ptr<belt_output::BeltLink> link) : runner_(std::move(link)) {}

  belt_output::SceneEncoder encoder_;
  belt_output::LinkRunner runner_;
  std::optional<std::pair<TimestampNs, belt_output::Clock::time_point>> origin_;
};

}  // namespace sov::replay
