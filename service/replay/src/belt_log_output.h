#pragma once
// `sovd replay --belt-log FILE`: every frame's scene through the belt encoder and BeltLink, as the
// daemon would send it, with a transport that has no belt behind it (NullTransport); one JSON line a
// frame sent (docs/formats.md, "Belt log"). Replay time is the recording's capture time, so the 200 ms
// staleness rule, the rate limit and the heartbeats are deterministic. Written under a temporary name and
// renamed into place at commit(), like the scene log.

#include <filesystem>

#include "sov/belt_output/belt_link.h"
#include "sov/belt_output/scene_encoder.h"
#include "sov/common/atomic_file.h"
#include "sov/common/result.h"
#include "sov/scene/scene_frame.h"

namespace sov::replay {

class BeltLogOutput {
 public:
  explicit BeltLogOutput(std::filesystem::path file, belt_output::EncoderConfig encoder = {},
                         belt_output::BeltLinkConfig link = {});

  Status open();
  /// Advances the link to the frame's capture time and offers it the frame's scene.
  Status add_scene(const scene::SceneFrame& frame);
  Status commit();

  const belt_output::BeltLink& link() const { return link_; }

 private:
  AtomicTextFile file_;
  belt_output::SceneEncoder encoder_;
  belt_output::BeltLink link_;
  bool write_failed_ = false;
};

}  // namespace sov::replay
