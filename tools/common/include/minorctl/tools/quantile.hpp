#pragma once
// The nearest-rank quantile of sorted values: the value at rank round(q (n - 1)). Shared by the
// cycle-timing statistics of the real-time loop and the study's tables.
#include <cstddef>
#include <vector>

namespace minorctl::tools {

// q in [0, 1]; sorted must be sorted ascending and not empty.
inline double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const std::size_t last = sorted.size() - 1;
  const auto rank = static_cast<std::size_t>(q * static_cast<double>(last) + 0.5);
  return sorted[rank < last ? rank : last];
}

}  // namespace minorctl::tools
