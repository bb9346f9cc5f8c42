#pragma once
// \brief The technician console's view of a belt transport: one line for the state, one for the
// counters (the PX4 print_status() habit).

#include <string>

#include "sov/belt_link/transport.h"

namespace sov::belt_link {

/// \brief "frames_sent=12 bytes_sent=345 ... link_losses=0", every counter, in declaration order.
std::string format_counters(const TransportCounters& c);
/// \brief "serial:/dev/ttyACM0 state=up\n" + format_counters() + "\n", then status_details() + "\n"
/// when the backend has any.
std::string format_status(const Transport& t);

}  // namespace sov::belt_link
