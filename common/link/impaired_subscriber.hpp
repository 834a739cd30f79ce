#pragma once
// ImpairedSubscriber<T>: a transport::Subscriber<T> decorator that holds received samples in
// an ImpairmentModel until they are due. Use it when only the receiving side can be changed
// (e.g. impairing a stream from a third-party writer); otherwise prefer ImpairedPublisher,
// which keeps each direction's config with its sender and times releases on its own thread.
//
// No thread: take() first drains the wrapped subscriber, stamping each sample's arrival with
// CLOCK_MONOTONIC at that moment, then returns the earliest due sample. Delay therefore
// counts from when take() drained the sample, so call take() at least as often as samples
// arrive (the 1 kHz loop does), and give the wrapped reader a history deep enough to hold
// what arrives between two calls (KEEP_LAST 1 keeps only the newest, as it would anyway).
// The outage schedule (Outage) starts at the first sample received.

#include <memory>
#include <utility>

#include "link/impaired_publisher.hpp"  // monotonic_now_ns
#include "link/impairment_model.hpp"
#include "transport/transport.hpp"

namespace teleop::link {

template <class T>
class ImpairedSubscriber final : public transport::Subscriber<T> {
 public:
  ImpairedSubscriber(std::unique_ptr<transport::Subscriber<T>> inner,
                     const ImpairmentConfig& config)
      : inner_(std::move(inner)), model_(config, std::nullopt) {}

  // info->receive_stamp_ns is the time the sample was released to the caller.
  bool take(T& sample, transport::SampleInfo* info = nullptr) override {
    const TimeNs now = monotonic_now_ns();
    drain(now);
    Held held;
    if (!model_.pop_due(now, held)) return false;
    sample = held.sample;
    if (info) {
      *info = held.info;
      info->receive_stamp_ns = now;
    }
    return true;
  }

  // True when a held sample is due, or new data may have arrived, within the timeout.
  bool wait(transport::Nanos timeout) override {
    const TimeNs deadline = monotonic_now_ns() + timeout.count();
    for (;;) {
      const TimeNs now = monotonic_now_ns();
      drain(now);
      const auto next = model_.next_release_ns();
      if (next && *next <= now) return true;
      if (now >= deadline) return false;
      const TimeNs until = next ? std::min(*next, deadline) : deadline;
      if (inner_->wait(transport::Nanos(until - now))) {
        drain(monotonic_now_ns());
        const auto due = model_.next_release_ns();
        if (due && *due <= monotonic_now_ns()) return true;
      }
    }
  }

  std::int32_t matched_count() const override { return inner_->matched_count(); }
  const std::string& topic() const override { return inner_->topic(); }
  const ImpairmentCounters& counters() const { return model_.counters(); }
  std::optional<TimeNs> schedule_start_ns() const { return model_.schedule_start_ns(); }

 private:
  struct Held {
    T sample;
    transport::SampleInfo info;
  };
  void drain(TimeNs now) {
    Held held;
    while (inner_->take(held.sample, &held.info)) {
      model_.start_schedule(now);  // the first sample received starts it; later calls do nothing
      model_.offer(held, now);
    }
  }

  std::unique_ptr<transport::Subscriber<T>> inner_;
  ImpairmentModel<Held> model_;
};

}  // namespace teleop::link
