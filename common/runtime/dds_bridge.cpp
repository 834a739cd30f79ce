#include "runtime/dds_bridge.hpp"

#include <time.h>

#include <cerrno>

namespace teleop::runtime {

void EventCounters::count(const transport::Event& e) {
  using transport::EventKind;
  switch (e.kind) {
    case EventKind::kDeadlineMissed: deadline_missed.fetch_add(1, std::memory_order_relaxed); break;
    case EventKind::kLivelinessChanged:
    case EventKind::kLivelinessLost: liveliness_changed.fetch_add(1, std::memory_order_relaxed); break;
    case EventKind::kIncompatibleQos: incompatible_qos.fetch_add(1, std::memory_order_relaxed); break;
    case EventKind::kSampleLost:
      sample_lost.fetch_add(static_cast<std::uint64_t>(std::max(1, e.total_count_change)),
                            std::memory_order_relaxed);
      break;
    case EventKind::kSampleRejected:
      // Per sample: one event may report several (total_count_change).
      sample_rejected.fetch_add(static_cast<std::uint64_t>(std::max(1, e.total_count_change)),
                                std::memory_order_relaxed);
      break;
    case EventKind::kPublicationMatched:
    case EventKind::kSubscriptionMatched: matched.store(e.current_count, std::memory_order_relaxed); break;
    case EventKind::kDataAvailable: break;
    // A participant event, never on an entity: Participant::peer_authentication() counts it.
    case EventKind::kPeerAuthenticationFailed: break;
  }
}

std::string InboxCounts::summary() const {
  std::string s;
  for (std::size_t i = 0; i < by_verdict.size(); ++i)
    s += (i ? " " : "") + std::string(safety::to_string(static_cast<safety::Verdict>(i))) + "=" +
         std::to_string(by_verdict[i]);
  return s + " queue_overflow=" + std::to_string(queue_overflow) + " vendor_rejected=" + std::to_string(vendor_rejected);
}

bool Doorbell::wait(std::int64_t timeout_ns) {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);  // sem_timedwait takes CLOCK_REALTIME
  const std::int64_t t = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec + timeout_ns;
  ts.tv_sec = static_cast<time_t>(t / 1'000'000'000LL);
  ts.tv_nsec = static_cast<long>(t % 1'000'000'000LL);
  while (sem_timedwait(&sem_, &ts) != 0) {
    if (errno != EINTR) return false;
  }
  // An RMW: it synchronises with the ring() it clears, so the flush after it sees that offer.
  pending_.exchange(false, std::memory_order_acq_rel);
  return true;
}

void PublisherThread::start() {
  if (boxes_.empty()) return;
  stop_ = false;
  thread_ = std::thread([this] {
    name_this_thread("dds-publish");
    while (!stop_.load(std::memory_order_relaxed)) {
      bell_.wait(10'000'000);
      for (auto* box : boxes_) box->flush();
    }
    for (auto* box : boxes_) box->flush();  // last values out before the entities go
  });
}

void PublisherThread::stop() {
  stop_ = true;
  bell_.ring();
  if (thread_.joinable()) thread_.join();
}

}  // namespace teleop::runtime
