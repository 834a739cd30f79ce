#pragma once
// The boundary between DDS threads and the 1 kHz thread of a service.
//
//   Inbox<T>:  an InPort (runtime/ports.hpp) whose ReceivePath is fed by the subscriber's
//              listener (vendor thread) with the receive time on this process's steady
//              clock. Rejected samples never leave the listener: they are counted by verdict.
//              The 1 kHz thread drains the queue each cycle.
//   Outbox<T>: an OutPort. Reliable streams: a single-slot mailbox the 1 kHz thread fills
//              (never blocks); the PublisherThread publishes the newest value, because a
//              reliable write may wait up to max_blocking_time for acknowledgements.
//              Best-effort streams: published by the 1 kHz thread itself in offer(): such a
//              write never waits for a peer (nor does the link layer's, which queues), and
//              handing it over cost a publisher-thread wake-up per sample, 2-3 % of a core
//              per service at 1 kHz (docs/cost.md). The 1 kHz thread calls no other DDS
//              function.

#include <semaphore.h>

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "link/impaired_publisher.hpp"
#include "runtime/ports.hpp"
#include "runtime/realtime_loop.hpp"
#include "runtime/spsc_queue.hpp"
#include "runtime/triple_buffer.hpp"
#include "safety/validation.hpp"
#include "transport/transport.hpp"

namespace teleop::runtime {

// DDS events of one entity, readable from any thread.
struct EventCounters {
  std::atomic<std::uint64_t> deadline_missed{0};
  std::atomic<std::uint64_t> liveliness_changed{0};
  std::atomic<std::uint64_t> incompatible_qos{0};
  std::atomic<std::uint64_t> sample_lost{0};
  std::atomic<std::uint64_t> sample_rejected{0};  // by the vendor (e.g. malformed payload)
  std::atomic<std::int32_t> matched{0};
  void count(const transport::Event& e);
};

template <class T, class Limits>
class Inbox final : public InPort<T> {
 public:
  // `timing`: safety::WriterSession (a second writer is heard only after the session writer
  // has been silent that long) and safety::LateFilter.
  Inbox(transport::Participant& participant, const std::string& topic, const transport::Qos& qos,
        std::uint32_t vehicle_id, const Limits& limits, const safety::ReceiveTiming& timing = {},
        std::size_t queue_capacity = 256)
      : path_(vehicle_id, limits, timing, queue_capacity) {
    subscriber_ = participant.create_subscriber<T>(topic, qos, [this](const transport::Event& e) {
      events_.count(e);
      if (e.kind == transport::EventKind::kDataAvailable) on_data();
    });
    ready_.store(true, std::memory_order_release);
    on_data();  // anything that arrived before ready_
  }
  ~Inbox() override {
    ready_.store(false);
    std::lock_guard<std::mutex> lock(take_mutex_);
    subscriber_.reset();
  }

  bool pop(Received<T>& out) override { return path_.pop(out); }
  void close() override {
    std::lock_guard<std::mutex> lock(take_mutex_);  // waits for a listener taking samples now
    ready_.store(false, std::memory_order_release);
  }
  InboxCounts counts() const override {
    InboxCounts c = path_.counts();
    c.deadline_missed = events_.deadline_missed.load(std::memory_order_relaxed);
    c.vendor_rejected = events_.sample_rejected.load(std::memory_order_relaxed);
    return c;
  }
  // Calls f(const Received<T>&) for each accepted sample in arrival order.
  template <class F>
  std::size_t drain(F&& f) {
    std::size_t n = 0;
    for (Received<T> r; pop(r); ++n) f(r);
    return n;
  }
  std::uint64_t rejected(safety::Verdict v) const { return counts().rejected(v); }
  std::uint64_t writer_sessions() const { return counts().writer_sessions; }
  const EventCounters& events() const { return events_; }

 private:
  void on_data() {
    if (!ready_.load(std::memory_order_acquire)) return;
    std::lock_guard<std::mutex> lock(take_mutex_);  // one taker, even if two vendor threads call
    if (!subscriber_ || !ready_.load(std::memory_order_relaxed)) return;  // closed meanwhile
    T sample;
    transport::SampleInfo info;
    while (subscriber_->take(sample, &info)) path_.receive(sample, info.writer_id, monotonic_ns());
  }

  ReceivePath<T, Limits> path_;
  EventCounters events_;
  std::atomic<bool> ready_{false};
  std::mutex take_mutex_;
  std::unique_ptr<transport::Subscriber<T>> subscriber_;
};

// Wakes the publisher thread; never blocks. Rings coalesce until the publisher has woken:
// a vehicle offering feedback and state in one cycle costs one wake-up, not two (the second
// post used to wake the thread again to find both slots already flushed).
class Doorbell {
 public:
  Doorbell() { sem_init(&sem_, 0, 0); }
  ~Doorbell() { sem_destroy(&sem_); }
  void ring() {
    if (!pending_.exchange(true, std::memory_order_acq_rel)) sem_post(&sem_);
  }
  // Waits until rung. Clears the ring before returning, so what is offered after the
  // caller's next reads rings again: no offer is left unflushed, so no periodic wake-up is
  // needed (it cost 100 wake-ups/s: docs/cost.md).
  void wait();

 private:
  sem_t sem_;
  std::atomic<bool> pending_{false};
};

class OutboxBase {
 public:
  virtual ~OutboxBase() = default;
  virtual void flush() = 0;  // publisher thread
  virtual bool needs_thread() const = 0;  // false: offer() publishes itself
};

template <class T>
class Outbox final : public OutboxBase, public OutPort<T> {
 public:
  // `impairment` (the link layer, off by default) is applied on this sending side: the
  // publisher thread hands samples to it and its release thread publishes them when due.
  Outbox(transport::Participant& participant, const std::string& topic, const transport::Qos& qos,
         Doorbell& bell, const link::ImpairmentConfig& impairment = {},
         link::ReleaseThreadOptions release = {})
      : bell_(bell), direct_(qos.reliability == transport::Reliability::kBestEffort) {
    auto raw = participant.create_publisher<T>(topic, qos,
                                               [this](const transport::Event& e) { events_.count(e); });
    auto impaired = link::impair(std::move(raw), impairment, release);
    impaired_ = impaired.get();
    publisher_ = std::move(impaired);
  }
  // 1 kHz thread.
  void offer(const T& sample) override {
    if (direct_) {
      offered_.fetch_add(1, std::memory_order_relaxed);
      publish(sample);
      return;
    }
    slot_.write(sample);
    bell_.ring();
  }
  void flush() override {
    T sample;
    if (slot_.read(sample)) publish(sample);
  }
  bool needs_thread() const override { return !direct_; }
  std::uint64_t published() const override { return published_.load(std::memory_order_relaxed); }
  std::uint64_t offered() const { return direct_ ? offered_.load(std::memory_order_relaxed) : slot_.writes(); }
  std::uint64_t failed() const { return failed_.load(std::memory_order_relaxed); }
  const EventCounters& events() const { return events_; }
  std::int32_t matched() const { return publisher_->matched_count(); }
  link::ImpairmentCounters link_counters() const override { return impaired_->counters(); }

 private:
  void publish(const T& sample) {
    if (publisher_->publish(sample)) published_.fetch_add(1, std::memory_order_relaxed);
    else failed_.fetch_add(1, std::memory_order_relaxed);
  }

  Doorbell& bell_;
  const bool direct_;  // best effort: offer() publishes
  TripleBuffer<T> slot_;
  link::ImpairedPublisher<T>* impaired_ = nullptr;  // owned by publisher_
  std::unique_ptr<transport::Publisher<T>> publisher_;
  EventCounters events_;
  std::atomic<std::uint64_t> offered_{0};  // direct_ only; else slot_.writes()
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> failed_{0};
};

// Drains every outbox that needs it when rung (stop() rings too); no thread at all
// when none does (a station: its only stream, the reference, is best effort).
class PublisherThread {
 public:
  explicit PublisherThread(Doorbell& bell) : bell_(bell) {}
  ~PublisherThread() { stop(); }
  void add(OutboxBase& box) {
    if (box.needs_thread()) boxes_.push_back(&box);
  }
  void start();
  void stop();

 private:
  Doorbell& bell_;
  std::vector<OutboxBase*> boxes_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace teleop::runtime
