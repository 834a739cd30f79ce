#include "runtime/realtime_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace teleop::runtime {
namespace {

void sleep_until(std::int64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1'000'000'000LL), static_cast<long>(t_ns % 1'000'000'000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

std::int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

void name_this_thread(const char* name) { pthread_setname_np(pthread_self(), name); }

std::string LoopStats::summary() const {
  char buf[320];
  const double overrun_pct =
      cycles ? 100.0 * static_cast<double>(overruns) / static_cast<double>(cycles) : 0.0;
  std::snprintf(buf, sizeof buf,
                "cycles=%llu period_jitter_us p50=%.0f p99=%.0f p99.9=%.0f max=%.0f | "
                "wake_late_us p99.9=%.0f | step_us p99.9=%.0f | overruns=%llu (%.4f%%) missed=%llu",
                static_cast<unsigned long long>(cycles), period_jitter_us.percentile(0.5),
                period_jitter_us.percentile(0.99), period_jitter_us.percentile(0.999),
                period_jitter_us.max(), wake_lateness_us.percentile(0.999),
                step_duration_us.percentile(0.999), static_cast<unsigned long long>(overruns),
                overrun_pct, static_cast<unsigned long long>(missed_cycles));
  return buf;
}

RealtimeLoop::RealtimeLoop(RealtimeConfig config) : config_(config) {}

RealtimeLoop::~RealtimeLoop() { stop(); }

void RealtimeLoop::start(std::function<void(const Tick&)> step) {
  step_ = std::move(step);
  stop_ = false;
  running_ = true;
  if (config_.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    warnings_ += std::string("mlockall refused (") + std::strerror(errno) + "); ";
  thread_ = std::thread([this] { run(); });
  if (config_.fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = config_.fifo_priority;
    const int rc = pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp);
    if (rc != 0)
      warnings_ += "SCHED_FIFO priority " + std::to_string(config_.fifo_priority) + " refused (" +
                   std::strerror(rc) + "); ";
  }
  if (config_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(config_.cpu, &set);
    const int rc = pthread_setaffinity_np(thread_.native_handle(), sizeof set, &set);
    if (rc != 0)
      warnings_ += "affinity to cpu " + std::to_string(config_.cpu) + " refused (" +
                   std::strerror(rc) + "); ";
  }
  if (!warnings_.empty()) std::fprintf(stderr, "realtime: warning: %scontinuing\n", warnings_.c_str());
}

void RealtimeLoop::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  running_ = false;
}

void RealtimeLoop::run() {
  name_this_thread("rt-loop");
  const auto period = static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
  Tick tick;
  tick.dt_s = static_cast<double>(period) * 1e-9;
  std::int64_t deadline = monotonic_ns() + period;
  std::int64_t previous_wake = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    sleep_until(deadline);
    const std::int64_t wake = monotonic_ns();
    tick.deadline_ns = deadline;
    tick.now_ns = wake;
    step_(tick);
    const std::int64_t done = monotonic_ns();

    ++stats_.cycles;
    stats_.wake_lateness_us.add(static_cast<double>(wake - deadline) * 1e-3);
    if (previous_wake != 0)
      stats_.period_jitter_us.add(std::abs(static_cast<double>(wake - previous_wake - period)) * 1e-3);
    stats_.step_duration_us.add(static_cast<double>(done - wake) * 1e-3);
    previous_wake = wake;

    deadline += period;
    ++tick.index;
    if (done > deadline) {
      ++stats_.overruns;
      // Skip the cycles already lost instead of running them back to back.
      const std::int64_t behind = (done - deadline) / period + 1;
      stats_.missed_cycles += static_cast<std::uint64_t>(behind);
      deadline += behind * period;
      tick.index += static_cast<std::uint64_t>(behind);
    }
  }
}

}  // namespace teleop::runtime
