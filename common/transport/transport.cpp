#include "transport/transport.hpp"

#include <stdexcept>

#include "transport/cyclonedds/cyclonedds_participant.hpp"
#include "transport/fastdds/fastdds_participant.hpp"
#include "transport/inproc/inproc_participant.hpp"

namespace teleop::transport {

std::string to_string(EventKind k) {
  switch (k) {
    case EventKind::kDataAvailable: return "data_available";
    case EventKind::kDeadlineMissed: return "deadline_missed";
    case EventKind::kLivelinessChanged: return "liveliness_changed";
    case EventKind::kLivelinessLost: return "liveliness_lost";
    case EventKind::kPublicationMatched: return "publication_matched";
    case EventKind::kSubscriptionMatched: return "subscription_matched";
    case EventKind::kIncompatibleQos: return "incompatible_qos";
    case EventKind::kSampleLost: return "sample_lost";
    case EventKind::kSampleRejected: return "sample_rejected";
    case EventKind::kPeerAuthenticationFailed: return "peer_authentication_failed";
  }
  return "unknown";
}

std::string to_string(MessageKind k) {
  switch (k) {
    case MessageKind::kReference: return "Reference";
    case MessageKind::kFeedback: return "Feedback";
    case MessageKind::kVehicleState: return "VehicleState";
    case MessageKind::kPing: return "Ping";
  }
  return "unknown";
}

std::string topic_name(std::uint32_t vehicle_id, const std::string& stream) {
  return "teleop/v" + std::to_string(vehicle_id) + "/" + stream;
}

void validate(const Qos& q) {
  auto positive = [](const std::optional<Nanos>& d) { return !d || d->count() > 0; };
  if (q.history == HistoryKind::kKeepLast && q.depth < 1)
    throw std::invalid_argument("qos: history depth " + std::to_string(q.depth) +
                                " must be >= 1 for keep_last");
  if (!positive(q.deadline)) throw std::invalid_argument("qos: deadline must be > 0");
  if (!positive(q.lifespan)) throw std::invalid_argument("qos: lifespan must be > 0");
  if (!positive(q.liveliness_lease))
    throw std::invalid_argument("qos: liveliness lease must be > 0");
  if (q.heartbeat_period.count() <= 0)
    throw std::invalid_argument("qos: heartbeat period must be > 0");
  if (q.max_blocking_time.count() < 0)
    throw std::invalid_argument("qos: max blocking time must be >= 0");
}

std::unique_ptr<Participant> make_participant(const ParticipantConfig& config, EventHandler on_event) {
  if (config.domain_id > 232)
    throw std::invalid_argument("dds: domain id " + std::to_string(config.domain_id) +
                                " must be <= 232");
  switch (config.vendor) {
    case Vendor::kFastDds: return make_fastdds_participant(config, std::move(on_event));
    case Vendor::kCycloneDds: return make_cyclonedds_participant(config);
    case Vendor::kInProc:
      // Never silently drop security (e.g. `--vendor inproc` over a secure config).
      if (config.security.enabled)
        throw std::invalid_argument("dds: security is enabled but vendor inproc has no DDS Security");
      return make_inproc_participant(config);
  }
  throw std::invalid_argument("dds: unknown vendor");
}

}  // namespace teleop::transport
