#pragma once
// The real-time runner: one dedicated thread runs `step` at a fixed rate on an absolute
// deadline (clock_nanosleep TIMER_ABSTIME on CLOCK_MONOTONIC, so sleep error never
// accumulates). The loop knows nothing of DDS: a service's step hands received samples over
// from queues and publishes only best-effort streams itself (runtime/dds_bridge.hpp).
//
// Optional SCHED_FIFO priority, mlockall and CPU affinity come from config; if the process
// is not permitted, a warning is printed once and the loop runs anyway.
//
// Statistics, kept in stats::LogHistogram (fixed size, no allocation while running, within
// 0.2 % of the exact percentiles up to 134 s):
//   wake lateness   = actual wake-up - scheduled deadline
//   period jitter   = |actual period - nominal period|
//   overruns        = cycles whose step finished after the next deadline (missed cycles are
//                     skipped, not bunched up).

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "stats/histogram.hpp"

namespace teleop::runtime {

struct RealtimeConfig {
  double rate_hz = 1000.0;
  int fifo_priority = 0;   // 0 = normal scheduling; 1..99 = SCHED_FIFO
  bool lock_memory = false;
  int cpu = -1;            // -1 = no affinity
};

struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  std::uint64_t missed_cycles = 0;
  stats::LogHistogram wake_lateness_us;
  stats::LogHistogram period_jitter_us;
  stats::LogHistogram step_duration_us;
  std::string summary() const;  // one line with p50/p99/p99.9 and overrun %
};

struct Tick {
  std::uint64_t index = 0;     // 0, 1, 2, ...
  std::int64_t deadline_ns = 0;  // scheduled wake-up, CLOCK_MONOTONIC [ns]
  std::int64_t now_ns = 0;       // actual wake-up [ns]
  double dt_s = 0.001;           // nominal period [s]
};

class RealtimeLoop {
 public:
  explicit RealtimeLoop(RealtimeConfig config);
  ~RealtimeLoop();  // stops and joins
  RealtimeLoop(const RealtimeLoop&) = delete;
  RealtimeLoop& operator=(const RealtimeLoop&) = delete;

  // Starts the thread. `step` must not block, allocate or throw.
  void start(std::function<void(const Tick&)> step);
  void stop();  // asks the thread to end after the current cycle and joins it
  bool running() const { return running_.load(); }
  // Valid after stop() (read only from the thread that stopped the loop).
  const LoopStats& stats() const { return stats_; }
  // Warnings about refused priority/locking/affinity (empty if all granted).
  const std::string& warnings() const { return warnings_; }

 private:
  void run();
  RealtimeConfig config_;
  std::function<void(const Tick&)> step_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  LoopStats stats_;
  std::string warnings_;
};

// Names the calling thread (<= 15 characters; `top -H`, /proc/PID/task/TID/comm): the cost
// breakdown (docs/cost.md) attributes CPU time per thread by these names. New threads
// inherit the name of the thread that creates them.
void name_this_thread(const char* name);

// CLOCK_MONOTONIC now [ns]: the steady clock every service uses for its own watchdogs.
std::int64_t monotonic_ns();

}  // namespace teleop::runtime
