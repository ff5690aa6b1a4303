// Internal: the order statistics bvh_eval.py takes with numpy (median, linear percentile),
// so the fake's canonical frame matches the scorer's to the micrometre.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace proprio::drivers::fake::detail {

// numpy.percentile(x, p) with the default linear interpolation; 0 for an empty span.
inline double percentile(std::span<const double> x, double p) {
  if (x.empty()) return 0.0;
  std::vector<double> v(x.begin(), x.end());
  std::sort(v.begin(), v.end());
  const double pos = (static_cast<double>(v.size()) - 1.0) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

inline double median(std::span<const double> x) { return percentile(x, 50.0); }

}  // namespace proprio::drivers::fake::detail
