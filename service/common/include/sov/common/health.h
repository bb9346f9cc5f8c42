#pragma once
// \brief Health of a stage, a device or a whole frame, as the scene log and the console show it.

#include <string_view>

namespace sov {

enum class Health { kOk, kDegraded, kFault };

constexpr std::string_view to_string(Health h) {
  switch (h) {
    case Health::kOk: return "ok";
    case Health::kDegraded: return "degraded";
    case Health::kFault: return "fault";
  }
  return "fault";
}

/// The worse of two health values.
constexpr Health worst(Health a, Health b) {
  return static_cast<int>(a) > static_cast<int>(b) ? a : b;
}

}  // namespace sov
