#include "transport/fastdds/fastdds_qos.hpp"

#include <filesystem>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "transport/participant_slots.hpp"

namespace teleop::transport::fastdds {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;
using frtps::Duration_t;

// Participant lease and announcement: discovery bookkeeping only. Safety comes from our own
// watchdogs (DESIGN.md §3), so the lease is long enough never to drop a peer on a busy VM.
constexpr std::int32_t kParticipantLeaseS = 10;
constexpr std::uint32_t kAnnouncementPeriodNs = 500'000'000;  // + 1 s = 1.5 s

Duration_t to_duration(Nanos d) {
  const auto ns = std::max<std::int64_t>(d.count(), 0);
  return Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                    static_cast<std::uint32_t>(ns % 1'000'000'000));
}
Duration_t to_duration(const std::optional<Nanos>& d) {
  return d ? to_duration(*d) : frtps::c_TimeInfinite;
}

std::string describe(const std::optional<Nanos>& d) {
  return d ? std::to_string(d->count() / 1000) + "us" : std::string("inf");
}

}  // namespace

std::string describe(const Qos& q) {
  std::ostringstream s;
  s << to_string(q.reliability) << ", " << to_string(q.durability) << ", "
    << to_string(q.history);
  if (q.history == HistoryKind::kKeepLast) s << " " << q.depth;
  s << ", deadline " << describe(q.deadline) << ", lifespan " << describe(q.lifespan)
    << ", liveliness " << to_string(q.liveliness) << " " << describe(q.liveliness_lease)
    << ", heartbeat " << q.heartbeat_period.count() / 1000 << "us, max_blocking "
    << q.max_blocking_time.count() / 1000 << "us";
  return s.str();
}

namespace {

// --- QoS ----------------------------------------------------------------------------------

template <class EntityQos>
void apply_common(EntityQos& q, const Qos& qos, bool shared_memory) {
  q.reliability().kind = qos.reliability == Reliability::kReliable
                             ? dds::RELIABLE_RELIABILITY_QOS
                             : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = to_duration(qos.max_blocking_time);
  q.durability().kind = qos.durability == Durability::kTransientLocal
                            ? dds::TRANSIENT_LOCAL_DURABILITY_QOS
                            : dds::VOLATILE_DURABILITY_QOS;
  q.history().kind =
      qos.history == HistoryKind::kKeepLast ? dds::KEEP_LAST_HISTORY_QOS : dds::KEEP_ALL_HISTORY_QOS;
  q.history().depth = qos.depth;
  if (qos.history == HistoryKind::kKeepLast) {
    // Fast DDS refuses depth > max_samples_per_instance (default 400); types are unkeyed.
    auto& limits = q.resource_limits();
    if (limits.max_samples_per_instance >= 0 && limits.max_samples_per_instance < qos.depth)
      limits.max_samples_per_instance = qos.depth;
    if (limits.max_samples >= 0 && limits.max_samples < qos.depth) limits.max_samples = qos.depth;
  }
  q.deadline().period = to_duration(qos.deadline);
  q.lifespan().duration = to_duration(qos.lifespan);
  switch (qos.liveliness) {
    case LivelinessKind::kAutomatic: q.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS; break;
    case LivelinessKind::kManualByParticipant:
      q.liveliness().kind = dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS;
      break;
    case LivelinessKind::kManualByTopic:
      q.liveliness().kind = dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
      break;
  }
  q.liveliness().lease_duration = to_duration(qos.liveliness_lease);
  // Fast DDS requires announcement_period < lease_duration for a finite lease.
  q.liveliness().announcement_period =
      qos.liveliness_lease ? to_duration(*qos.liveliness_lease / 2) : frtps::c_TimeInfinite;
  if (shared_memory)
    q.data_sharing().automatic();
  else
    q.data_sharing().off();
}

}  // namespace

dds::DataWriterQos writer_qos(dds::Publisher* pub, const Qos& qos, bool shared_memory) {
  dds::DataWriterQos q = pub->get_default_datawriter_qos();
  apply_common(q, qos, shared_memory);
  q.reliable_writer_qos().times.heartbeatPeriod = to_duration(qos.heartbeat_period);
  q.publish_mode().kind = dds::SYNCHRONOUS_PUBLISH_MODE;
  return q;
}

dds::DataReaderQos reader_qos(dds::Subscriber* sub, const Qos& qos, bool shared_memory) {
  dds::DataReaderQos q = sub->get_default_datareader_qos();
  apply_common(q, qos, shared_memory);
  return q;
}

namespace {

// --- participant ----------------------------------------------------------------------------

frtps::rtps::Locator_t udp_locator(const std::string& address, const char* what) {
  frtps::rtps::Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  if (!frtps::rtps::IPLocator::isIPv4(address) ||
      !frtps::rtps::IPLocator::setIPv4(loc, address))
    throw std::invalid_argument(std::string("fastdds: ") + what + " '" + address +
                                "' is not an IPv4 address");
  loc.port = 0;  // 0 = the standard RTPS port mapping, per participant index
  return loc;
}

// Shared by the transport's sending threads.
class WireLoss {
 public:
  WireLoss(double probability, std::size_t seed)
      : probability_(probability), rng_(static_cast<std::uint64_t>(seed)) {}
  bool drop() {
    std::lock_guard<std::mutex> lock(mutex_);
    return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < probability_;
  }

 private:
  const double probability_;
  std::mutex mutex_;
  std::mt19937_64 rng_;
};

}  // namespace

// DDS Security: the builtin plugins of Fast DDS 2.9 (Debian builds them in), configured
// through participant properties. Paths become "file://" + absolute path, so the working
// directory of the service does not matter (Fast DDS 2.9 accepts no other URI form, not
// even "file:/abs").
void add_security(dds::DomainParticipantQos& q, const SecurityConfig& s) {
  if (!s.enabled) return;
  const auto uri = [](const std::string& field, const std::string& path) {
    if (path.empty()) throw std::invalid_argument("fastdds: security '" + field + "' is empty");
    return "file://" + std::filesystem::absolute(path).lexically_normal().string();
  };
  auto& props = q.properties().properties();
  const auto set = [&props](const std::string& name, const std::string& value) {
    props.emplace_back(name, value);
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set(auth + "identity_ca", uri("identity_ca", s.identity_ca));
  set(auth + "identity_certificate", uri("identity_certificate", s.identity_certificate));
  set(auth + "private_key", uri("private_key", s.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set(access + "permissions_ca", uri("permissions_ca", s.permissions_ca));
  set(access + "governance", uri("governance", s.governance));
  set(access + "permissions", uri("permissions", s.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

std::string security_hint(const ParticipantConfig& c) {
  return c.security.enabled
             ? " (DDS Security on: the vendor log above says which document or check failed)"
             : "";
}

dds::DomainParticipantQos participant_qos(const ParticipantConfig& c) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos q = factory->get_default_participant_qos();
  q.name(c.name);

  auto& builtin = q.wire_protocol().builtin;
  builtin.discovery_config.leaseDuration = Duration_t(kParticipantLeaseS, 0);
  builtin.discovery_config.leaseDuration_announcementperiod = Duration_t(1, kAnnouncementPeriodNs);

  std::shared_ptr<eprosima::fastdds::rtps::SocketTransportDescriptor> udp;
  if (c.wire_drop_probability > 0.0) {
    auto lossy = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    // Whole datagrams, Bernoulli(p), seeded from the participant: a lossy link. Not the
    // descriptor's drop*Percentage knobs: those are deterministic accumulators applied per
    // submessage, and a datagram is dropped if any of its submessages is, so a reliable
    // repair batching >= 1/p samples is dropped every time and the stream never recovers
    // (measured: 14 of 50 samples after 10 s at p = 0.3).
    auto loss = std::make_shared<WireLoss>(c.wire_drop_probability,
                                           std::hash<std::string>{}(c.name) ^ c.domain_id);
    lossy->messages_filter_ = [loss](frtps::rtps::CDRMessage_t&) { return loss->drop(); };
    udp = lossy;
  } else {
    udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  }
  // Initial peers with port 0 expand to the participant slots of dds.max_pairs per address.
  udp->maxInitialPeersRange = participant_slots(c.max_pairs);
  if (c.loopback_only)
    udp->interfaceWhiteList = {"127.0.0.1"};
  else
    udp->interfaceWhiteList = c.interfaces;

  auto& transport = q.transport();
  transport.use_builtin_transports = false;
  transport.user_transports.clear();
  transport.user_transports.push_back(udp);
  if (c.shared_memory)
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());

  builtin.initialPeersList.clear();
  std::vector<std::string> peers = c.peers;
  if (c.loopback_only && peers.empty()) peers.push_back("127.0.0.1");
  for (const auto& p : peers) builtin.initialPeersList.push_back(udp_locator(p, "peer"));

  if (c.loopback_only) {
    // Unicast-only locators: `lo` has no MULTICAST flag here, so nothing may depend on the
    // default SPDP multicast group. Port 0 = filled in from the participant index.
    const auto lo = udp_locator("127.0.0.1", "loopback address");
    builtin.metatrafficMulticastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.clear();
    builtin.metatrafficUnicastLocatorList.push_back(lo);
    q.wire_protocol().default_multicast_locator_list.clear();
    q.wire_protocol().default_unicast_locator_list.clear();
    q.wire_protocol().default_unicast_locator_list.push_back(lo);
  }
  return q;
}

// Fast DDS 2.9.1 numbers automatic participant ids with a per-process counter that never
// goes down, so a process that creates and destroys participants (tests, reconnects) soon
// listens beyond the initial-peers port range and is never discovered. We take the lowest
// index free on this host instead (participant_slots.hpp); a clash with a participant
// starting at the same instant is resolved by Fast DDS moving to the next port. With unicast
// discovery an index beyond the slots of dds.max_pairs would never be found: refused.
std::int32_t participant_index(const ParticipantConfig& c) {
  const auto index = free_participant_index(c.domain_id, participant_slot_limit(c.domain_id));
  if (unicast_discovery(c) && (!index || *index >= participant_slots(c.max_pairs)))
    throw std::runtime_error(slots_exhausted(c.domain_id, c.max_pairs));
  return index ? static_cast<std::int32_t>(*index) : -1;  // -1: Fast DDS chooses
}

// Intraprocess delivery is a process-wide Fast DDS setting: the last participant created
// decides it. Off whenever shared memory is off, so in-process tests really use the wire.
void set_intraprocess(bool on) {
  frtps::LibrarySettingsAttributes att = frtps::xmlparser::XMLProfileManager::library_settings();
  att.intraprocess_delivery = on ? frtps::INTRAPROCESS_FULL : frtps::INTRAPROCESS_OFF;
  frtps::xmlparser::XMLProfileManager::library_settings(att);
}

}  // namespace teleop::transport::fastdds
