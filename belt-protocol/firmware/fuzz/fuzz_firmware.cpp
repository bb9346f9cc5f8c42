// libFuzzer target for the firmware core: arbitrary input is cut into operations (serial bytes, CAN
// segments on either host id, whole frames, clock steps with a render), so every path of the core -
// deframing, message handling, Config, supervision and rendering - runs on hostile input. The core
// must never crash, read out of bounds or exceed its actuator limits.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>

#include "sov/belt/can.hpp"
#include "sov/belt_fw/firmware.hpp"

namespace {

using namespace sov::belt;

void check(const fw::ActuatorFrame& f, const fw::Firmware& core) {
  if (f.count != core.layout().count) std::abort();
  if (f.active() > core.config().max_active && f.motor[0].pattern != fw::Pattern::kLinkLost) std::abort();
  for (std::size_t i = 0; i < f.motor.size(); ++i) {
    const fw::ActuatorState& m = f.motor[i];
    if (static_cast<std::uint8_t>(m.pattern) > fw::kPatternMax) std::abort();
    if (i >= f.count && m.pattern != fw::Pattern::kOff) std::abort();
    if (m.pattern != fw::Pattern::kOff && m.intensity > core.config().intensity_max) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::span<const std::uint8_t> in(data, size);
  if (in.empty()) return 0;
  // First byte: the layout (1 .. 32 actuators, a ring or an arc).
  const std::uint8_t count = static_cast<std::uint8_t>(in[0] % 32 + 1);
  const bool arc = (in[0] & 0x20) != 0;
  const auto core = std::make_unique<fw::Firmware>(fw::ActuatorLayout{
      count, arc ? std::int16_t{-9000} : std::int16_t{0},
      static_cast<std::uint16_t>(arc ? 18000 / count : 36000 / count), (in[0] & 0x40) == 0});
  in = in.subspan(1);
  std::uint32_t now = 0;
  while (in.size() >= 2) {
    const std::uint8_t op = in[0];
    const std::size_t len = std::min<std::size_t>(in[1], in.size() - 2);
    const std::span<const std::uint8_t> chunk = in.subspan(2, len);
    in = in.subspan(2 + len);
    switch (op & 3) {
      case 0: core->feed_serial(chunk, now); break;
      case 1:
        core->feed_can(
            (op & 4) ? kCanIdHostScene : kCanIdHostControl,
            chunk.first(std::min<std::size_t>(chunk.size(), (op & 8) ? kCanFdMtu : kCanClassicMtu)), now);
        break;
      case 2: core->feed_frame(chunk, now); break;
      case 3: now += static_cast<std::uint32_t>(op >> 2) * 37u; break;
    }
    check(core->render(now), *core);
    std::span<const std::uint8_t> out;
    while (core->pop_output(out)) {
      Message m;
      if (!decode(out, m).ok()) std::abort();  // the belt only ever sends valid frames
    }
  }
  return 0;
}
