#include "runtime/dds_bridge.hpp"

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

void Doorbell::wait() {
  while (sem_wait(&sem_) != 0 && errno == EINTR) {
  }
  // An RMW: it synchronises with the ring() it clears, so the flush after it sees that offer.
  pending_.exchange(false, std::memory_order_acq_rel);
}

void PublisherThread::start() {
  if (boxes_.empty()) return;
  stop_ = false;
  thread_ = std::thread([this] {
    name_this_thread("dds-publish");
    while (!stop_.load(std::memory_order_relaxed)) {
      bell_.wait();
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
