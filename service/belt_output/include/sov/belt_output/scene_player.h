#pragma once
// \brief Plays recorded scene frames (a recording's gt/objects.jsonl or a replay's scene log) to a
// BeltLink in real time: frame i is encoded and offered at start + (t_i - t_0), as if the pipeline
// had just produced it, and the link is serviced in between (heartbeats, Config, the belt's status).
// The caller owns the clock and the sleeping: step(now) does what is due, next_wakeup() says when to
// call again, so tests drive it with made-up time points.

#include <cstddef>
#include <optional>
#include <vector>

#include "sov/belt_output/belt_link.h"
#include "sov/belt_output/scene_encoder.h"
#include "sov/scene/scene_frame.h"

namespace sov::belt_output {

class ScenePlayer {
 public:
  /// \param loop start again from the first frame after the last one (a scene with the ids kept)
  ScenePlayer(std::vector<scene::SceneFrame> frames, EncoderConfig encoder = {}, bool loop = false);

  /// \brief Offers every frame whose time has come by `now` (only the newest is sent: the link
  /// keeps no queue) and services the link at `now`. False once every frame was offered (never when
  /// looping). Called at next_wakeup() it misses no frame and no heartbeat.
  bool step(BeltLink& link, Clock::time_point now);

  /// \brief The earlier of the next frame's time and the link's next deadline.
  Clock::time_point next_wakeup(const BeltLink& link, Clock::time_point now) const;

  std::size_t frames_offered() const { return offered_; }

 private:
  Clock::time_point due(std::size_t i) const;

  std::vector<scene::SceneFrame> frames_;
  SceneEncoder encoder_;
  bool loop_;
  std::optional<Clock::time_point> start_;
  std::size_t next_ = 0;
  std::size_t offered_ = 0;
  Clock::duration loop_period_{};  ///< a whole pass, one frame interval included
  std::size_t pass_ = 0;
};

}  // namespace sov::belt_output
