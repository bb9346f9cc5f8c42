#pragma once
// \brief One line of the belt log that `sovd replay --belt-log FILE` writes (docs/formats.md,
// "Belt log"): a frame handed to the belt transport, as JSON.

#include <string>

#include "sov/belt_output/belt_link.h"

namespace sov::belt_output {

/// \brief {"t": ns, "seq": n, "type": "scene", "bytes": "5356...", "objects": n, "alerts": [...]}
/// t is the capture time for scenes, the send time otherwise; "objects" and "alerts" only for scenes.
/// Also "sent": the send time, ns. No trailing newline.
std::string belt_log_line(const SentFrame& frame);

/// Names of the SceneFrame alert bits set in `alerts`, in bit order ("drop_ahead", "head_height",
/// "approaching", "path_blocked", "sensor_degraded", "host_battery_low").
std::string alerts_json(std::uint8_t alerts);

}  // namespace sov::belt_output
