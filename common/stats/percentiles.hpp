#pragma once
// Percentile summaries for latency and jitter figures (RTT, loop period, release lateness).
// Exact nearest-rank percentiles on a copy; O(n log n), for reporting, never for the 1 kHz
// loop (that one feeds stats::LogHistogram, histogram.hpp, which answers the same ranks
// within a stated relative error). The q-quantile of n samples is the sample of rank
// ceil(q n) (1-based, at least 1): it is always one of the samples.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace teleop::stats {

struct Summary {
  std::size_t count = 0;
  double mean = 0, p50 = 0, p90 = 0, p99 = 0, p999 = 0, max = 0, min = 0;
};

// 0-based index of the nearest-rank q-quantile among n > 0 sorted samples.
inline std::uint64_t nearest_rank_index(std::uint64_t n, double q) {
  const double rank = std::ceil(q * static_cast<double>(n));
  const std::uint64_t i = rank < 1 ? 0 : static_cast<std::uint64_t>(rank) - 1;
  return std::min(i, n - 1);
}

inline double nearest_rank(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  return sorted[static_cast<std::size_t>(nearest_rank_index(sorted.size(), q))];
}

// Exact nearest-rank q-quantile of the unsorted values [first, last), reordering them (O(n));
// no allocation (a running median over a stack window, too).
inline double quantile_in_place(double* first, double* last, double q) {
  if (first == last) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(nearest_rank_index(static_cast<std::uint64_t>(last - first), q));
  std::nth_element(first, first + k, last);
  return first[k];
}
inline double quantile_in_place(std::vector<double>& values, double q) {
  return quantile_in_place(values.data(), values.data() + values.size(), q);
}

inline Summary summarize(std::vector<double> values) {
  Summary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  s.min = values.front();
  s.max = values.back();
  s.p50 = nearest_rank(values, 0.50);
  s.p90 = nearest_rank(values, 0.90);
  s.p99 = nearest_rank(values, 0.99);
  s.p999 = nearest_rank(values, 0.999);
  return s;
}

// "n=10000 p50=41.2 p90=55.0 p99=80.1 p99.9=130.4 max=412.0" (values in the caller's unit)
inline std::string to_string(const Summary& s) {
  char buf[192];
  std::snprintf(buf, sizeof buf, "n=%zu p50=%.1f p90=%.1f p99=%.1f p99.9=%.1f max=%.1f",
                s.count, s.p50, s.p90, s.p99, s.p999, s.max);
  return buf;
}

}  // namespace teleop::stats
