#include "sov/belt_sim/sim_loop.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <tuple>

#include <poll.h>

namespace sov::belt_sim {

namespace {

struct ObserverContext {
  StateLog* log;
};

void on_rx(void* ctx, const belt::fw::RxEvent& e, std::uint32_t now_ms) {
  static_cast<ObserverContext*>(ctx)->log->rx(now_ms, e);
}

/// The counters whose change is worth a line of its own (errors and link events).
auto error_counters(const belt::fw::FirmwareCounters& c) {
  return std::make_tuple(c.rx_crc_errors, c.rx_framing_errors, c.rx_rejected, c.scenes_old,
                         c.heartbeats_incompatible, c.link_losses);
}

}  // namespace

int run_loop(Port& port, belt::fw::Firmware& fw, StateLog& log, std::optional<std::int64_t> exit_after_ms,
             const volatile std::sig_atomic_t& stop) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  auto now_ms = [start] {
    return static_cast<std::uint32_t>(
        std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count());
  };
  ObserverContext ctx{&log};
  fw.set_observer(&on_rx, &ctx);
  log.start(now_ms(), port.describe(), fw.layout());

  belt::fw::ActuatorFrame last = fw.render(now_ms());
  belt::fw::LinkPhase last_link = fw.link_phase();
  log.actuators(now_ms(), last_link, last);
  auto last_errors = error_counters(fw.counters());
  int code = 0;
  while (stop == 0) {
    if (exit_after_ms && static_cast<std::int64_t>(now_ms()) >= *exit_after_ms) break;
    pollfd p{port.poll_fd(), POLLIN, 0};
    const int r = ::poll(&p, 1, kPollMs);  // fd -1 (input ended) just waits
    if (r < 0 && errno != EINTR) {
      log.error(now_ms(), std::string("poll: ") + std::strerror(errno));
      code = 1;
      break;
    }
    if (r > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)) != 0) {
      const Status st = port.read_into(fw, now_ms());
      if (!st.ok()) {
        log.error(now_ms(), st.error().message);
        code = 1;
        break;
      }
    }
    const std::uint32_t t = now_ms();
    const belt::fw::ActuatorFrame& f = fw.render(t);
    if (!(f == last) || fw.link_phase() != last_link) {
      last = f;
      last_link = fw.link_phase();
      log.actuators(t, last_link, last);
    }
    if (error_counters(fw.counters()) != last_errors) {
      last_errors = error_counters(fw.counters());
      log.counters(t, "counters", fw.counters(), port.tx_dropped());
    }
    std::span<const std::uint8_t> out;
    while (fw.pop_output(out)) {
      port.send(out);
      log.tx(t, out[3], static_cast<std::uint16_t>(out[4] | out[5] << 8));
    }
  }
  log.counters(now_ms(), "exit", fw.counters(), port.tx_dropped());
  fw.set_observer(nullptr, nullptr);
  return code;
}

}  // namespace sov::belt_sim
