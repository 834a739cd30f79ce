#pragma once
// Per-channel decimation to a rate: forwards a sample when its log time is within half a
// period of the next due time, then schedules the next one period later. Averages exactly
// `rate_hz` on a faster stream (1 kHz -> 50 Hz forwards every 20th sample) and forwards
// every sample of a slower one. The half-period slack matters for a stream at a multiple of
// the rate with jitter (100 Hz -> 50 Hz): without it a sample 0.1 ms early misses its slot
// and the next one is taken, 33 Hz instead of 50. After a gap longer than a period it
// restarts from the sample (no burst to catch up).
// Pure and allocation-free once the channel exists.

#include <cstdint>
#include <vector>

namespace teleop::live {

class Decimator {
 public:
  explicit Decimator(double rate_hz) : period_ns_(static_cast<std::int64_t>(1e9 / rate_hz)) {}

  // `channel` is a small dense id (the recorder's channel id).
  bool admit(std::uint16_t channel, std::int64_t log_time_ns) {
    if (channel >= next_due_ns_.size()) next_due_ns_.resize(channel + 1u, kNever);
    std::int64_t& due = next_due_ns_[channel];
    if (due != kNever && log_time_ns < due - period_ns_ / 2) return false;
    const bool on_schedule = due != kNever && log_time_ns - due < period_ns_;
    due = (on_schedule ? due : log_time_ns) + period_ns_;
    return true;
  }

  std::int64_t period_ns() const { return period_ns_; }

 private:
  static constexpr std::int64_t kNever = INT64_MIN;
  std::int64_t period_ns_;
  std::vector<std::int64_t> next_due_ns_;
};

}  // namespace teleop::live
