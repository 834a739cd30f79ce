#pragma once
// A node's typed ports, the same under both hosts:
//
//   InPort<T>:  what the node drains each cycle -- accepted samples only, with their receive
//               time on the receiver's clock. Every sample on the way in goes through one
//               ReceivePath: safety::Validator (content, per-writer sequence, writer session),
//               counted by verdict; a rejected sample never reaches the node.
//   OutPort<T>: what the node offers each cycle; never blocks.
//
// The real-time host feeds a ReceivePath from the DDS listener (runtime::Inbox) and drains
// OutPorts through the publisher thread (runtime::Outbox); the lockstep host feeds it from the
// impairment model on the virtual clock and hands offered samples to the model.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>

#include "link/impairment_model.hpp"
#include "runtime/spsc_queue.hpp"
#include "safety/validation.hpp"

namespace teleop::runtime {

template <class T>
struct Received {
  T sample;
  std::int64_t received_ns = 0;  // steady clock of the receiver [ns]
  std::uint64_t writer_id = 0;
};

// Counts of one incoming stream, readable from any thread.
struct InboxCounts {
  std::array<std::uint64_t, static_cast<std::size_t>(safety::Verdict::kCount)> by_verdict{};
  std::uint64_t queue_overflow = 0;   // valid samples the node did not drain in time
  std::uint64_t writer_sessions = 0;  // 1 if undisturbed, +1 per handover
  std::uint64_t deadline_missed = 0;  // DDS deadline events (0 under lockstep)
  std::uint64_t vendor_rejected = 0;  // samples the DDS vendor refused (malformed payloads)

  std::uint64_t accepted() const { return by_verdict[0]; }
  std::uint64_t rejected() const {
    std::uint64_t n = 0;
    for (std::size_t i = 1; i < by_verdict.size(); ++i) n += by_verdict[i];
    return n;
  }
  std::uint64_t rejected(safety::Verdict v) const { return by_verdict[static_cast<std::size_t>(v)]; }
  // Refused for what they are (content, sequence, writer), not for when they came: a late
  // sample is a stall's backlog (safety::LateFilter), counted by rejected(kLate).
  std::uint64_t rejected_invalid() const { return rejected() - rejected(safety::Verdict::kLate); }
  // "accepted=5 wrong_vehicle=0 ... queue_overflow=0 vendor_rejected=0"
  std::string summary() const;
};

template <class T>
class InPort {
 public:
  virtual ~InPort() = default;
  // The node's thread: the next accepted sample in arrival order.
  virtual bool pop(Received<T>& out) = 0;
  virtual InboxCounts counts() const = 0;
  // The node is stopping: no sample is counted or queued after this returns, so what pop()
  // still yields and counts() add up (a node drains and logs it before its exit summary).
  virtual void close() {}
};

template <class T>
class OutPort {
 public:
  virtual ~OutPort() = default;
  virtual void offer(const T& sample) = 0;
  virtual std::uint64_t published() const = 0;
  virtual link::ImpairmentCounters link_counters() const = 0;
};

// Validator + verdict counters + queue to the node: one producer (a DDS listener thread or
// the lockstep host), one consumer (the node).
template <class T, class Limits>
class ReceivePath final : public InPort<T> {
 public:
  ReceivePath(std::uint32_t vehicle_id, const Limits& limits, const safety::ReceiveTiming& timing,
              std::size_t queue_capacity = 256)
      : validator_(vehicle_id, limits, timing), queue_(queue_capacity) {}

  // Producer side; `now_ns` is the receiver's clock.
  safety::Verdict receive(const T& sample, std::uint64_t writer_id, std::int64_t now_ns) {
    const safety::Verdict v = validator_.validate(sample, writer_id, now_ns);
    by_verdict_[static_cast<std::size_t>(v)].fetch_add(1, std::memory_order_relaxed);
    writer_sessions_.store(validator_.session().sessions(), std::memory_order_relaxed);
    if (v == safety::Verdict::kAccepted && !queue_.push(Received<T>{sample, now_ns, writer_id}))
      overflow_.fetch_add(1, std::memory_order_relaxed);
    return v;
  }

  bool pop(Received<T>& out) override { return queue_.pop(out); }
  InboxCounts counts() const override {
    InboxCounts c;
    for (std::size_t i = 0; i < c.by_verdict.size(); ++i) c.by_verdict[i] = by_verdict_[i].load(std::memory_order_relaxed);
    c.queue_overflow = overflow_.load(std::memory_order_relaxed);
    c.writer_sessions = writer_sessions_.load(std::memory_order_relaxed);
    return c;
  }

 private:
  safety::Validator<T, Limits> validator_;  // producer only
  SpscQueue<Received<T>> queue_;
  std::array<std::atomic<std::uint64_t>, static_cast<std::size_t>(safety::Verdict::kCount)> by_verdict_{};
  std::atomic<std::uint64_t> overflow_{0};
  std::atomic<std::uint64_t> writer_sessions_{0};
};

}  // namespace teleop::runtime
