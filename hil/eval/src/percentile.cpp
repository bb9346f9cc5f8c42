#include "sov/eval/percentile.h"

#include <algorithm>
#include <cstddef>

namespace sov::eval {

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  const double last = static_cast<double>(values.size() - 1);
  const auto k =
      std::min(values.size() - 1, static_cast<std::size_t>(std::clamp(p / 100.0 * last, 0.0, last) + 0.5));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace sov::eval
