#include "aravis_rig.h"

#include <algorithm>

namespace sov::camera {
namespace {

std::chrono::microseconds until(AravisRig::Clock::time_point deadline) {
  return std::max(std::chrono::microseconds{0},
                  std::chrono::duration_cast<std::chrono::microseconds>(deadline - AravisRig::Clock::now()));
}

}  // namespace

RigCounters& RigCounters::operator+=(const RigCounters& o) {
  frames += o.frames;
  drops += o.drops;
  incomplete += o.incomplete;
  unpaired += o.unpaired;
  return *this;
}

AravisRig::AravisRig(std::vector<std::unique_ptr<AravisCamera>> cameras, TimestampNs pair_tolerance_ns)
    : cameras_(std::move(cameras)), pairer_(pair_tolerance_ns) {}

Result<std::unique_ptr<AravisRig>> AravisRig::open(const AravisOptions& options,
                                                   std::atomic<device::DeviceState>& phase) {
  phase = device::DeviceState::kOpening;
  const bool paired = options.device_ids.size() == 2;
  const CameraSettings& s = options.settings;
  std::vector<std::string> ids = options.device_ids;
  if (ids.empty()) ids.emplace_back();  // the first camera found
  std::vector<std::unique_ptr<AravisCamera>> cameras;
  for (const std::string& id : ids) {
    Result<std::unique_ptr<AravisCamera>> cam = AravisCamera::open(AravisRequest{
        id, paired ? s.width : 2 * s.width, s.height, s.fps, options.buffer_count, options.packet_socket});
    if (!cam) return cam.error();
    cameras.push_back(std::move(*cam));
  }
  phase = device::DeviceState::kConfiguring;
  const AravisCamera& first = *cameras.front();
  if (!paired && first.width() % 2 != 0) {
    return make_error(ErrorCode::kUnsupported,
                      first.details() + ": an odd width cannot be split into two images");
  }
  if (paired && (cameras[1]->width() != first.width() || cameras[1]->height() != first.height())) {
    return make_error(ErrorCode::kUnsupported, "the pair's images differ in size: " + first.details() +
                                                   " and " + cameras[1]->details());
  }
  const double fps = first.frame_rate() > 0.0 ? first.frame_rate() : s.fps;
  const auto tolerance = static_cast<TimestampNs>(options.pair_tolerance_periods * 1e9 / fps);
  std::unique_ptr<AravisRig> rig(new AravisRig(std::move(cameras), tolerance));
  for (const auto& cam : rig->cameras_) {
    if (Status st = cam->start_acquisition(); !st) return st.error();
  }
  return rig;
}

Result<std::optional<StampedFrame>> AravisRig::take(int side, std::chrono::microseconds timeout) {
  Result<AravisFrame> f = cameras_[side]->pop(timeout);
  if (f || cameras_[side]->packets_arrived()) last_heard_[side] = Clock::now();
  if (!f) return f.error();
  if (!f->complete) {
    ++counters_.incomplete;
    // A buffer whose leader was lost has no id (0); the gap the next id shows includes it.
    if (f->frame_id == 0) {
      ++unknown_ids_[side];
    } else {
      (void)track(side, f->frame_id);
    }
    update_drops();
    return std::optional<StampedFrame>{};
  }
  const FrameIdTracker::Step step = track(side, f->frame_id);
  // Older than a frame already delivered: too late to use (a drop).
  if (!step.late) ++whole_[side];
  update_drops();
  if (step.late) return std::optional<StampedFrame>{};
  return std::optional<StampedFrame>{
      StampedFrame{clocks_[side].map(f->device_ns, f->arrival_ns), step.sequence, std::move(f->image)}};
}

FrameIdTracker::Step AravisRig::track(int side, std::uint64_t frame_id) {
  const FrameIdTracker::Step step = ids_[side].next(frame_id);
  if (step.late) return step;
  if (!newest_[side]) lead_[side] = unknown_ids_[side];  // id-less buffers before the first id
  unknown_ids_[side] = 0;                                // later ones lie in the gap just seen
  newest_[side] = step.sequence;
  return step;
}

void AravisRig::update_drops() {
  // Every sequence number up to the newest that was not taken whole is a frame lost.
  std::uint64_t drops = 0;
  for (std::size_t side = 0; side < cameras_.size(); ++side) {
    const std::uint64_t slots = newest_[side] ? lead_[side] + *newest_[side] + 1 : 0;
    drops += slots + unknown_ids_[side] - whole_[side];
  }
  counters_.drops = drops;
}

Result<CapturedPair> AravisRig::next(Clock::time_point deadline) {
  Result<CapturedPair> pair = cameras_.size() == 2 ? next_paired(deadline) : next_split(deadline);
  if (pair) ++counters_.frames;
  return pair;
}

Result<CapturedPair> AravisRig::next_split(Clock::time_point deadline) {
  for (;;) {
    Result<std::optional<StampedFrame>> f = take(0, until(deadline));
    if (!f) return f.error();
    if (!*f) continue;  // incomplete: counted; wait for the next one within the deadline
    StampedFrame& frame = **f;
    const int half = frame.image.cols / 2;
    CapturedPair pair;
    pair.t = frame.t;
    pair.sequence = frame.sequence;
    pair.left = frame.image.colRange(0, half).clone();
    pair.right = frame.image.colRange(half, 2 * half).clone();
    return pair;
  }
}

Result<CapturedPair> AravisRig::next_paired(Clock::time_point deadline) {
  for (;;) {
    // Take what both streams already hold, then pair.
    for (int side = 0; side < 2; ++side) {
      for (;;) {
        Result<std::optional<StampedFrame>> f = take(side, std::chrono::microseconds{0});
        if (!f) {
          if (f.error().code != ErrorCode::kTimeout) return f.error();
          break;
        }
        if (*f) pairer_.push(side, std::move(**f));
      }
    }
    std::optional<std::pair<StampedFrame, StampedFrame>> p = pairer_.pop_pair();
    counters_.unpaired = pairer_.unpaired();
    if (p) {
      if (p->first.image.type() != p->second.image.type()) {
        return make_error(ErrorCode::kUnsupported,
                          "the pair's cameras deliver different pixel formats: " + cameras_[0]->details() +
                              " and " + cameras_[1]->details());
      }
      CapturedPair pair;
      pair.t = p->first.t;  // the left camera's exposure
      pair.sequence = p->first.sequence;
      pair.left = std::move(p->first.image);
      pair.right = std::move(p->second.image);
      return pair;
    }
    const std::chrono::microseconds remaining = until(deadline);
    if (remaining.count() <= 0) return make_error(ErrorCode::kTimeout, "no pair from " + details());
    // Wait on the side that has nothing queued: without it there is no pair.
    const int side = pairer_.empty(0) ? 0 : 1;
    Result<std::optional<StampedFrame>> f = take(side, remaining);
    if (!f && f.error().code != ErrorCode::kTimeout) return f.error();
    if (f && *f) pairer_.push(side, std::move(**f));
  }
}

std::optional<AravisRig::Clock::time_point> AravisRig::last_heard() const {
  std::optional<Clock::time_point> oldest;
  for (std::size_t side = 0; side < cameras_.size(); ++side) {
    if (!last_heard_[side]) return std::nullopt;
    if (!oldest || *last_heard_[side] < *oldest) oldest = last_heard_[side];
  }
  return oldest;
}

void AravisRig::mark_lost() {
  for (const auto& cam : cameras_) cam->mark_lost();
}

std::string AravisRig::details() const {
  std::string out = cameras_.size() == 2 ? "pair: " : "side by side: ";
  for (std::size_t i = 0; i < cameras_.size(); ++i) out += (i ? ", " : "") + cameras_[i]->details();
  return out;
}

Status AravisRig::set(CameraControl control, double value) {
  for (const auto& cam : cameras_) {
    if (Status s = cam->set(control, value); !s) return s;
  }
  return {};
}

}  // namespace sov::camera
