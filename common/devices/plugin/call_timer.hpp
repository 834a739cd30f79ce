#pragma once
// Times the calls a plugin's read()/write() make on the 1 kHz thread, allocation-free: a
// stats::LogHistogram (within 0.2 % of the exact percentiles) for the p50 / p99.9 at exit, and the budget rule: `overrun_limit` consecutive calls over `budget_us` fault
// the device for the rest of the run.

#include <chrono>
#include <cstdint>

#include "stats/histogram.hpp"

namespace teleop::devices {

class CallTimer {
 public:
  CallTimer(double budget_us, int overrun_limit) : budget_us_(budget_us), overrun_limit_(overrun_limit) {}

  // Runs `call`, records its duration; returns what it returned.
  template <class Call>
  auto time(Call&& call) {
    const auto start = std::chrono::steady_clock::now();
    struct Record {
      CallTimer* timer;
      std::chrono::steady_clock::time_point start;
      ~Record() { timer->record(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count()); }
    } record{this, start};  // records on return and when the call throws
    return call();
  }

  bool faulted() const { return consecutive_overruns_ >= overrun_limit_; }
  std::uint64_t calls() const { return calls_; }
  std::uint64_t overruns() const { return overruns_; }
  // Nearest-rank percentile of the recorded durations [us] (stats::LogHistogram); 0 if none.
  double percentile_us(double q) const { return durations_us_.percentile(q); }

 private:
  void record(double us);

  double budget_us_;
  int overrun_limit_;
  int consecutive_overruns_ = 0;
  std::uint64_t calls_ = 0;
  std::uint64_t overruns_ = 0;
  stats::LogHistogram durations_us_;
};

}  // namespace teleop::devices
