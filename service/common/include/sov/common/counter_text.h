#pragma once
// \brief Counters as one console line, `name=value name=value ...`, from a table of a struct's
// std::uint64_t members (the technician console prints every component's counters this way).

#include <cstddef>
#include <cstdint>
#include <string>

namespace sov {

template <typename Counters>
struct CounterField {
  const char* name;
  std::uint64_t Counters::*value;
};

template <typename Counters, std::size_t N>
std::string format_counter_fields(const Counters& c, const CounterField<Counters> (&fields)[N]) {
  std::string out;
  for (const CounterField<Counters>& f : fields) {
    if (!out.empty()) out += ' ';
    out += f.name;
    out += '=';
    out += std::to_string(c.*f.value);
  }
  return out;
}

}  // namespace sov
