// What every bench program reports of its repeated timings (docs/performance.md: medians of
// repeated runs, the machine being shared and noisy).
#pragma once

#include <algorithm>
#include <vector>

namespace ibr::bench {

// The median of `v` (the upper one of an even count); 0 for none.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace ibr::bench
