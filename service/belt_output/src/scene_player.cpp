#include "sov/belt_output/scene_player.h"

#include <algorithm>

namespace sov::belt_output {

ScenePlayer::ScenePlayer(std::vector<scene::SceneFrame> frames, EncoderConfig encoder, bool loop)
    : frames_(std::move(frames)), encoder_(encoder), loop_(loop && !frames_.empty()) {
  if (frames_.size() > 1) {
    const TimestampNs span = frames_.back().t - frames_.front().t;
    const TimestampNs interval = span / static_cast<TimestampNs>(frames_.size() - 1);
    loop_period_ = std::chrono::nanoseconds(span + interval);
  } else {
    loop_period_ = std::chrono::milliseconds(100);
  }
}

Clock::time_point ScenePlayer::due(std::size_t i) const {
  return *start_ + std::chrono::nanoseconds(frames_[i].t - frames_.front().t) +
         loop_period_ * static_cast<Clock::rep>(pass_);
}

bool ScenePlayer::step(BeltLink& link, Clock::time_point now) {
  if (!start_) start_ = now;
  while (next_ < frames_.size() && due(next_) <= now) {
    scene::SceneFrame f = frames_[next_];
    const Clock::time_point capture = due(next_);
    // The encoder tracks closing speeds on its own time line: give it the frame's played time.
    f.t = std::chrono::duration_cast<std::chrono::nanoseconds>(capture.time_since_epoch()).count();
    link.submit(encoder_.encode(f), capture);
    ++offered_;
    if (++next_ == frames_.size() && loop_) {
      next_ = 0;
      ++pass_;
    }
  }
  // Real time: never a time point in the past (a transport's deadlines count from it).
  link.service(now);
  return next_ < frames_.size();
}

Clock::time_point ScenePlayer::next_wakeup(const BeltLink& link, Clock::time_point now) const {
  Clock::time_point t = link.next_deadline(now);
  if (start_ && next_ < frames_.size()) t = std::min(t, due(next_));
  return std::max(t, now);
}

}  // namespace sov::belt_output
