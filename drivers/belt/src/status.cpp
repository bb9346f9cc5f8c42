#include "sov/belt_link/status.h"

#include "sov/common/counter_text.h"

namespace sov::belt_link {

std::string format_counters(const TransportCounters& c) {
  static constexpr CounterField<TransportCounters> kFields[] = {
      {"frames_sent", &TransportCounters::frames_sent},
      {"bytes_sent", &TransportCounters::bytes_sent},
      {"send_timeouts", &TransportCounters::send_timeouts},
      {"send_errors", &TransportCounters::send_errors},
      {"frames_received", &TransportCounters::frames_received},
      {"bytes_received", &TransportCounters::bytes_received},
      {"rx_discarded_bytes", &TransportCounters::rx_discarded_bytes},
      {"rx_bad_frames", &TransportCounters::rx_bad_frames},
      {"rx_queue_drops", &TransportCounters::rx_queue_drops},
      {"opens", &TransportCounters::opens},
      {"open_failures", &TransportCounters::open_failures},
      {"link_losses", &TransportCounters::link_losses},
  };
  return format_counter_fields(c, kFields);
}

std::string format_status(const Transport& t) {
  std::string out = t.describe() + " state=" + std::string(to_string(t.state())) + "\n" +
                    format_counters(t.counters()) + "\n";
  const std::string details = t.status_details();
  if (!details.empty()) out += details + "\n";
  return out;
}

}  // namespace sov::belt_link
