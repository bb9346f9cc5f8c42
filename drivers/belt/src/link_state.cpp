#include "sov/belt_link/transport.h"

namespace sov::belt_link {

std::string_view to_string(LinkState s) {
  switch (s) {
    case LinkState::kClosed: return "closed";
    case LinkState::kOpening: return "opening";
    case LinkState::kUp: return "up";
    case LinkState::kBackoff: return "backoff";
  }
  return "unknown";
}

}  // namespace sov::belt_link
