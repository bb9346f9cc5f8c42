#pragma once
// \brief The nearest-rank percentile the benchmarks and evaluation tools print.

#include <vector>

namespace sov::eval {

/// Percentile p (0..100) of the values, nearest rank (rounded); 0 when there are none.
double percentile(std::vector<double> values, double p);

}  // namespace sov::eval
