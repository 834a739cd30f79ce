#pragma once
// ImpairedPublisher<T>: a transport::Publisher<T> decorator that passes every sample through
// an ImpairmentModel before it reaches the wrapped publisher (any backend: fastdds,
// cyclonedds, inproc). This is the recommended way to impair a link: each service impairs
// what it SENDS, so the per-direction config lives with the sender (the station impairs its
// outgoing references, the vehicle its outgoing feedback and state) and one wrap at the
// place the publisher is created is all a service changes:
//
//   auto pub = link::impair(participant->create_publisher<msgs::Reference>(topic, qos),
//                           config.link.impair.reference);
//
// publish() never blocks on the link: it hands the sample to the model under a short lock and
// returns true (the link accepted it, even if the model will drop it). A release thread
// sleeps until the earliest release time, an absolute CLOCK_MONOTONIC deadline
// (condition_variable::wait_until on steady_clock, i.e. pthread_cond_clockwait, so an earlier
// sample offered meanwhile wakes it), then publishes what is due. The thread asks for 1 ns
// timer slack, because the default 50 us slack of a normal thread would dominate the
// lateness. Disabled config: no thread, publish() forwards directly (zero added latency).
//
// The outage schedule (Outage) starts at the first sample offered once the wrapped writer has
// matched a reader, so "down at 2 s" means 2 s after the link first carried a sample to a
// peer, whatever process start and discovery took.
//
// The lockstep runner does not use this class: it drives ImpairmentModel on its virtual clock.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#endif
#include <cstdio>
#include <cstring>

#include "link/impairment_model.hpp"
#include "transport/transport.hpp"

namespace teleop::link {

// CLOCK_MONOTONIC [ns]; libstdc++'s steady_clock is CLOCK_MONOTONIC on Linux.
inline TimeNs monotonic_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// How late the release thread published, relative to each sample's intended release time.
struct ReleaseStats {
  std::uint64_t released = 0;
  std::uint64_t publish_failed = 0;  // the wrapped publisher returned false
  double lateness_sum_s = 0.0;
  double lateness_max_s = 0.0;
  double mean_lateness_s() const { return released ? lateness_sum_s / released : 0.0; }
};

// How the release thread runs. Release lateness is bounded below by the machine's wake-up
// latency (the benchmark prints both); a real-time priority can shorten the tail under load,
// but on the shared VMs here it did not do so reliably, so it is off by default.
struct ReleaseThreadOptions {
  // > 0: SCHED_FIFO at this priority (1..99). If not permitted, a warning is printed to stderr
  // and the thread keeps the normal policy (services treat priorities the same way).
  int sched_fifo_priority = 0;
};

template <class T>
class ImpairedPublisher final : public transport::Publisher<T> {
 public:
  // Called on the release thread after each publish with the intended release time and the
  // time [ns, CLOCK_MONOTONIC] just before the wrapped publish() call. Keep it short.
  using ReleaseObserver = std::function<void(const ReleaseInfo&, TimeNs published_ns)>;

  // Throws std::invalid_argument for a bad config (naming the key), like every setup call.
  ImpairedPublisher(std::unique_ptr<transport::Publisher<T>> inner,
                    const ImpairmentConfig& config, ReleaseThreadOptions options = {},
                    ReleaseObserver observer = {})
      : inner_(std::move(inner)),
        model_(config, std::nullopt),
        options_(options),
        observer_(std::move(observer)),
        enabled_(config.enabled) {
    if (options_.sched_fifo_priority < 0 || options_.sched_fifo_priority > 99)
      throw std::invalid_argument("link release thread: sched_fifo_priority = " +
                                  std::to_string(options_.sched_fifo_priority) +
                                  " must be in [0, 99]");
    if (enabled_) release_thread_ = std::thread([this] { run(); });
  }

  ~ImpairedPublisher() override {
    if (!enabled_) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    release_thread_.join();  // samples still in flight are discarded, like a link torn down
  }

  ImpairedPublisher(const ImpairedPublisher&) = delete;
  ImpairedPublisher& operator=(const ImpairedPublisher&) = delete;

  bool publish(const T& sample) override {
    if (!enabled_) {
      passed_.fetch_add(1, std::memory_order_relaxed);
      const bool ok = inner_->publish(sample);
      if (!ok) failed_.fetch_add(1, std::memory_order_relaxed);
      return ok;
    }
    // The schedule's event; the vendor is asked (outside the link lock) only until it happened.
    const bool start = !scheduled_.load(std::memory_order_relaxed) && inner_->matched_count() > 0;
    bool earlier;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const TimeNs now = monotonic_now_ns();
      if (start) {
        model_.start_schedule(now);
        scheduled_.store(true, std::memory_order_relaxed);
      }
      const auto before = model_.next_release_ns();
      model_.offer(sample, now);
      const auto after = model_.next_release_ns();
      // Wake the release thread only if its deadline moved earlier: fewer wakes, less jitter.
      earlier = after && (!before || *after < *before);
    }
    if (earlier) wake_.notify_one();
    return true;
  }

  std::int32_t matched_count() const override { return inner_->matched_count(); }
  const std::string& topic() const override { return inner_->topic(); }

  ImpairmentCounters counters() const {
    std::lock_guard<std::mutex> lock(mutex_);
    ImpairmentCounters c = model_.counters();
    if (!enabled_) c.offered = c.delivered = c.scheduled = passed_.load();
    return c;
  }
  ReleaseStats release_stats() const {
    std::lock_guard<std::mutex> lock(mutex_);
    ReleaseStats s = stats_;
    if (!enabled_) s.publish_failed = failed_.load();
    return s;
  }
  std::size_t in_flight() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return model_.in_flight();
  }
  // When the outage schedule started [ns, CLOCK_MONOTONIC]; nullopt before (or disabled).
  std::optional<TimeNs> schedule_start_ns() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return model_.schedule_start_ns();
  }

 private:
  void run() {
#ifdef __linux__
    prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);  // best effort; lateness is measured anyway
    if (options_.sched_fifo_priority > 0) {
      sched_param param{};
      param.sched_priority = options_.sched_fifo_priority;
      const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
      if (err != 0)
        std::fprintf(stderr, "link: release thread of '%s' keeps normal priority (SCHED_FIFO %d: %s)\n",
                     inner_->topic().c_str(), options_.sched_fifo_priority, std::strerror(err));
    }
#endif
    using Clock = std::chrono::steady_clock;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      const auto next = model_.next_release_ns();
      if (!next) {
        wake_.wait(lock);
        continue;
      }
      const TimeNs now = monotonic_now_ns();
      if (*next > now) {
        // Spurious, early (earlier sample) or stop wakes all re-evaluate from the top.
        wake_.wait_until(lock, Clock::time_point(std::chrono::nanoseconds(*next)));
        continue;
      }
      T sample;
      ReleaseInfo info;
      while (!stop_ && model_.pop_due(now, sample, &info)) {
        lock.unlock();  // the wrapped publish may take a while; never hold the link lock
        const TimeNs published_ns = monotonic_now_ns();
        const bool ok = inner_->publish(sample);
        if (observer_) observer_(info, published_ns);
        lock.lock();
        const double late_s = (published_ns - info.release_ns) * 1e-9;
        ++stats_.released;
        if (!ok) ++stats_.publish_failed;
        stats_.lateness_sum_s += late_s;
        if (late_s > stats_.lateness_max_s) stats_.lateness_max_s = late_s;
      }
    }
  }

  std::unique_ptr<transport::Publisher<T>> inner_;
  mutable std::mutex mutex_;  // guards model_, stats_, stop_
  std::condition_variable wake_;
  ImpairmentModel<T> model_;
  ReleaseStats stats_;
  const ReleaseThreadOptions options_;
  ReleaseObserver observer_;
  const bool enabled_;
  bool stop_ = false;
  std::atomic<bool> scheduled_{false};    // the outage schedule has started
  std::atomic<std::uint64_t> passed_{0};  // disabled pass-through counters
  std::atomic<std::uint64_t> failed_{0};
  std::thread release_thread_;
};

// Wraps `inner` (shorthand that deduces T).
template <class T>
std::unique_ptr<ImpairedPublisher<T>> impair(std::unique_ptr<transport::Publisher<T>> inner,
                                             const ImpairmentConfig& config,
                                             ReleaseThreadOptions options = {}) {
  return std::make_unique<ImpairedPublisher<T>>(std::move(inner), config, options);
}

}  // namespace teleop::link
