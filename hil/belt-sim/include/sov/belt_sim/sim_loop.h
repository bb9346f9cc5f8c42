#pragma once
// \brief sov-belt-sim's main loop: poll() the port with a short timeout so supervision runs without
// input, feed the firmware, render, log every change, send what the firmware queued.

#include <csignal>
#include <cstdint>
#include <optional>

#include "sov/belt_fw/firmware.hpp"
#include "sov/belt_sim/port.h"
#include "sov/belt_sim/state_log.h"

namespace sov::belt_sim {

inline constexpr int kPollMs = 5;  // supervision granularity: the link-lost cue starts <= 5 ms late

/// \brief Runs until `stop` becomes non-zero, `exit_after_ms` has passed, or the port fails.
/// Returns the process exit code: 0 on a clean stop, 1 when the port failed.
int run_loop(Port& port, belt::fw::Firmware& fw, StateLog& log, std::optional<std::int64_t> exit_after_ms,
             const volatile std::sig_atomic_t& stop);

}  // namespace sov::belt_sim
