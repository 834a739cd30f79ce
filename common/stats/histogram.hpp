#pragma once
// The project's streaming percentile utility: a log-spaced histogram with a bounded relative
// error, allocation-free and O(1) per sample, so the 1 kHz thread can feed it (loop timing,
// round trip, device call times). Where every sample can be kept, stats::summarize()
// (percentiles.hpp) gives the exact nearest-rank figures; both answer the same question.
//
// Bins, in the caller's unit (microseconds everywhere in this project):
//   [0, kLowest)                        one bin (absolute error <= kLowest)
//   [2^e, 2^(e+1)), kMinExp <= e < kMaxExp   kSubBins equal bins per octave
//   [kHighest, inf)                     one overflow bin (its samples answer with max())
// A percentile is the nearest-rank sample's bin, answered by the bin's midpoint clamped to
// [min(), max()]. Inside an octave a bin is at most 2^e / kSubBins wide and starts at >= 2^e,
// so the answer is within kRelativeError = 1 / (2 kSubBins) = 0.195 % of the exact
// nearest-rank sample. In microseconds the covered range is 0.0625 us .. 134 s (the project
// supports round trips up to 30 s); 7938 32-bit counts, 31 KiB, no heap.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "stats/percentiles.hpp"

namespace teleop::stats {

class LogHistogram {
 public:
  static constexpr int kMinExp = -4;   // 2^-4 = 0.0625 (us)
  static constexpr int kMaxExp = 27;   // 2^27 = 134217728 (us) = 134 s
  static constexpr int kSubBins = 256;
  static constexpr double kRelativeError = 1.0 / (2.0 * kSubBins);
  static constexpr double kLowest = 1.0 / (1 << -kMinExp);
  static constexpr double kHighest = static_cast<double>(1LL << kMaxExp);

  // Negative and NaN samples count as 0.
  void add(double v) {
    if (!(v >= 0)) v = 0;
    ++bins_[index(v)];
    if (count_ == 0 || v < min_) min_ = v;
    if (count_ == 0 || v > max_) max_ = v;
    ++count_;
    sum_ += v;
  }
  void merge(const LogHistogram& o) {
    if (o.count_ == 0) return;
    for (std::size_t i = 0; i < kBins; ++i) bins_[i] += o.bins_[i];
    min_ = count_ ? std::min(min_, o.min_) : o.min_;
    max_ = count_ ? std::max(max_, o.max_) : o.max_;
    count_ += o.count_;
    sum_ += o.sum_;
  }

  std::uint64_t count() const { return count_; }
  std::uint64_t overflow() const { return bins_[kBins - 1]; }  // samples >= kHighest
  double min() const { return min_; }
  double max() const { return max_; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }

  // Nearest-rank q-quantile (q in [0, 1]): within kRelativeError of the exact sample of rank
  // ceil(q n) inside [kLowest, kHighest), within kLowest below; max() in the overflow bin;
  // 0 when empty.
  double percentile(double q) const {
    if (count_ == 0) return 0.0;
    const std::uint64_t rank = nearest_rank_index(count_, q) + 1;
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= rank) return i == kBins - 1 ? max_ : std::clamp(midpoint(i), min_, max_);
    }
    return max_;
  }

  // count, mean, min, max and p50/p90/p99/p99.9, the fields of the exact summarize().
  Summary summary() const {
    Summary s;
    s.count = static_cast<std::size_t>(count_);
    s.mean = mean();
    s.min = min_;
    s.max = max_;
    s.p50 = percentile(0.50);
    s.p90 = percentile(0.90);
    s.p99 = percentile(0.99);
    s.p999 = percentile(0.999);
    return s;
  }

 private:
  static constexpr std::size_t kOctaves = static_cast<std::size_t>(kMaxExp - kMinExp);
  static constexpr std::size_t kBins = 1 + kOctaves * kSubBins + 1;

  static std::size_t index(double v) {
    if (v < kLowest) return 0;
    if (v >= kHighest) return kBins - 1;
    int e = 0;
    const double m = std::frexp(v, &e);  // v = m 2^e, m in [0.5, 1): octave 2^(e-1)
    const auto octave = static_cast<std::size_t>(e - 1 - kMinExp);
    const auto sub = std::min(static_cast<std::size_t>((2.0 * m - 1.0) * kSubBins),
                              static_cast<std::size_t>(kSubBins - 1));
    return 1 + octave * kSubBins + sub;
  }
  static double midpoint(std::size_t i) {
    if (i == 0) return 0.5 * kLowest;
    const std::size_t octave = (i - 1) / kSubBins, sub = (i - 1) % kSubBins;
    const double base = std::ldexp(1.0, static_cast<int>(octave) + kMinExp);
    return base * (1.0 + (static_cast<double>(sub) + 0.5) / kSubBins);
  }

  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double min_ = 0, max_ = 0, sum_ = 0;
};

}  // namespace teleop::stats
