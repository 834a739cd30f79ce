#include "devices/plugin/call_timer.hpp"

#include <cmath>

namespace teleop::devices {

void CallTimer::record(double us) {
  ++calls_;
  if (us > budget_us_) {
    ++overruns_;
    ++consecutive_overruns_;
  } else if (!faulted()) {
    consecutive_overruns_ = 0;
  }
  int bin;
  if (us < 1000.0) bin = static_cast<int>(us * 10.0);
  else if (us < 100000.0) bin = kFineBins + static_cast<int>((us - 1000.0) / 10.0);
  else bin = kFineBins + kCoarseBins;
  ++bins_[static_cast<std::size_t>(bin)];
}

double CallTimer::percentile_us(double q) const {
  if (calls_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(calls_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    seen += bins_[i];
    if (seen >= rank && seen > 0) {
      const int b = static_cast<int>(i);
      return b < kFineBins ? 0.1 * (b + 1) : 1000.0 + 10.0 * (b - kFineBins + 1);
    }
  }
  return 100000.0;
}

}  // namespace teleop::devices
