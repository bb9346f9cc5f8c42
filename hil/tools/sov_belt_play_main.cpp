// sov-belt-play: drives a belt (or sov-belt-sim) from a file of scene frames (a replay's scene log
// or a recording's gt/objects.jsonl) in real time, through the daemon's own belt path: SceneEncoder,
// BeltLink (rate limit, alerts first, staleness, heartbeats, Config) and the transport make_transport
// builds from --belt. Frame i goes out at start + (t_i - t_0); --loop plays the file again and again.
// SIGINT/SIGTERM end it in order (a Stopping heartbeat: the belt goes quiet at once); the link
// status goes to stderr at the end and, with --status-ms, periodically.

#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "sov/belt_link/factory.h"
#include "sov/belt_output/belt_link.h"
#include "sov/belt_output/link_status.h"
#include "sov/belt_output/scene_player.h"
#include "sov/common/cli.h"
#include "sov/scene/scene_file.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_signal(int) {
  g_stop = 1;
}

// The belt's frames are read at least this often, whatever the schedule (the transport's
// receive_timeout is 0: service() never waits).
constexpr std::chrono::milliseconds kPoll{10};

}  // namespace

int main(int argc, char** argv) {
  using sov::belt_output::Clock;
  sov::cli::Parser p("sov-belt-play", "SCENES.jsonl --belt SPEC [options]",
                     "Plays scene frames to a belt in real time through the daemon's belt link.");
  p.set_positionals("SCENES.jsonl (a scene log, or gt/objects.jsonl of a recording)", 1, 1);
  p.add_option("--belt", "SPEC", "transport: serial:/dev/ttyACM0[@baud], can:can0[,fd], usb[:VID:PID]");
  p.add_switch("--loop", "play the file again and again");
  p.add_option("--duration-ms", "N", "stop after N ms (default: at the end of the file, never with --loop)");
  p.add_option("--rate", "HZ", "scene rate limit (default 15)");
  p.add_option("--status-ms", "N", "print the link status to stderr every N ms");
  if (auto code = p.parse_or_exit_code(argc, argv)) return *code;
  const auto spec = p.value("--belt");
  if (!spec) {
    std::fprintf(stderr, "sov-belt-play: --belt SPEC is required\n");
    return sov::cli::kUsageExit;
  }
  auto duration = p.int_value("--duration-ms", 1, INT64_MAX);
  auto status_ms = p.int_value("--status-ms", 1, INT64_MAX);
  auto rate = p.double_value("--rate", 0.1, 1000);
  if (!duration || !status_ms || !rate) {
    const sov::Error& e = !duration ? duration.error() : !status_ms ? status_ms.error() : rate.error();
    std::fprintf(stderr, "%s\n", e.message.c_str());
    return sov::cli::kUsageExit;
  }
  auto frames = sov::scene::read_scene_file(p.positionals()[0]);
  if (!frames) {
    std::fprintf(stderr, "sov-belt-play: %s\n", frames.error().message.c_str());
    return sov::cli::kUsageExit;
  }
  auto transport = sov::belt_link::make_transport(*spec);
  if (!transport) {
    std::fprintf(stderr, "sov-belt-play: %s\n", transport.error().message.c_str());
    return sov::cli::kUsageExit;
  }
  sov::belt_output::BeltLinkConfig config;
  config.scene_rate_hz = rate->value_or(15.0);
  sov::belt_output::BeltLink link(std::move(*transport), config);
  sov::belt_output::ScenePlayer player(std::move(*frames), {}, p.has("--loop"));

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const Clock::time_point start = Clock::now();
  const auto end =
      duration->has_value() ? std::optional(start + std::chrono::milliseconds(**duration)) : std::nullopt;
  Clock::time_point next_status = start;
  while (!g_stop) {
    const Clock::time_point now = Clock::now();
    if (end && now >= *end) break;
    const bool more = player.step(link, now);
    if (!more && !end) break;
    if (*status_ms && now >= next_status) {
      std::fputs(sov::belt_output::format_link_status(link, now).c_str(), stderr);
      next_status = now + std::chrono::milliseconds(**status_ms);
    }
    std::this_thread::sleep_until(std::min(player.next_wakeup(link, Clock::now()), Clock::now() + kPoll));
  }
  link.stop(Clock::now());
  std::fputs(sov::belt_output::format_link_status(link, Clock::now()).c_str(), stderr);
  return 0;
}
