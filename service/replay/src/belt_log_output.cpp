#include "belt_log_output.h"

#include "sov/belt_output/belt_log.h"
#include "sov/belt_output/null_transport.h"

namespace sov::replay {
namespace {

belt_output::Clock::time_point replay_time(TimestampNs t) {
  return belt_output::Clock::time_point(std::chrono::nanoseconds(t));
}

}  // namespace

BeltLogOutput::BeltLogOutput(std::filesystem::path file, belt_output::EncoderConfig encoder,
                             belt_output::BeltLinkConfig link)
    : file_(std::move(file)), encoder_(encoder), link_(std::make_unique<belt_output::NullTransport>(), link) {
  link_.set_sent_observer([this](const belt_output::SentFrame& f) {
    file_.stream() << belt_output::belt_log_line(f) << '\n';
    if (!file_.stream()) write_failed_ = true;
  });
}

Status BeltLogOutput::open() {
  return file_.open();
}

Status BeltLogOutput::add_scene(const scene::SceneFrame& frame) {
  const auto t = replay_time(frame.t);
  link_.advance_to(t);
  link_.submit(encoder_.encode(frame), t);
  link_.service(t);
  if (write_failed_) return make_error(ErrorCode::kIo, file_.target().string() + ": write failed");
  return {};
}

Status BeltLogOutput::commit() {
  return file_.commit();
}

}  // namespace sov::replay
