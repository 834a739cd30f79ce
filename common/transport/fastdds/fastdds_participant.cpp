// Fast DDS 2.9.1 backend: one DomainParticipant per teleop Participant, one Topic per name,
// every neutral QoS policy applied explicitly, listeners attached at creation.
//
// Lifetime: writers and readers hold a shared_ptr to the participant core, so the vendor
// participant is deleted only after its last entity, whatever order the user destroys them.

#include "transport/fastdds/fastdds_participant.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "transport/fastdds/fastdds_types.hpp"

namespace teleop::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;
using frtps::Duration_t;
using frtps::types::ReturnCode_t;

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

std::string policy_name(dds::QosPolicyId_t id) {
  switch (id) {
    case dds::DURABILITY_QOS_POLICY_ID: return "durability";
    case dds::DEADLINE_QOS_POLICY_ID: return "deadline";
    case dds::LIVELINESS_QOS_POLICY_ID: return "liveliness";
    case dds::RELIABILITY_QOS_POLICY_ID: return "reliability";
    case dds::HISTORY_QOS_POLICY_ID: return "history";
    case dds::OWNERSHIP_QOS_POLICY_ID: return "ownership";
    case dds::PRESENTATION_QOS_POLICY_ID: return "presentation";
    case dds::DESTINATIONORDER_QOS_POLICY_ID: return "destination_order";
    case dds::LATENCYBUDGET_QOS_POLICY_ID: return "latency_budget";
    case dds::PARTITION_QOS_POLICY_ID: return "partition";
    case dds::DATAREPRESENTATION_QOS_POLICY_ID: return "data_representation";
    case dds::TYPECONSISTENCYENFORCEMENT_QOS_POLICY_ID: return "type_consistency";
    case dds::DISABLEPOSITIVEACKS_QOS_POLICY_ID: return "disable_positive_acks";
    default: return "policy#" + std::to_string(static_cast<int>(id));
  }
}

std::string reject_reason(dds::SampleRejectedStatusKind k) {
  switch (k) {
    case dds::NOT_REJECTED: return "not rejected";
    case dds::REJECTED_BY_INSTANCES_LIMIT: return "instances limit";
    case dds::REJECTED_BY_SAMPLES_LIMIT: return "samples limit";
    case dds::REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT: return "samples per instance limit";
  }
  return "unknown";
}

// FNV-1a over the 16 GUID bytes of the publication handle: stable per remote writer.
std::uint64_t hash_handle(const dds::InstanceHandle_t& h) {
  std::uint64_t x = 1469598103934665603ULL;
  for (std::size_t i = 0; i < 16; ++i) {
    x ^= static_cast<std::uint8_t>(h.value[i]);
    x *= 1099511628211ULL;
  }
  return x;
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Calls the user handler on a vendor thread; a throwing handler must not unwind into
// Fast DDS.
void emit(const EventHandler& handler, const Event& e) {
  if (!handler) return;
  try {
    handler(e);
  } catch (...) {
  }
}

Event make_event(EventKind kind, const std::string& topic, std::int32_t total,
                 std::int32_t change, std::int32_t current, std::string detail = {}) {
  Event e;
  e.kind = kind;
  e.topic = topic;
  e.total_count = total;
  e.total_count_change = change;
  e.current_count = current;
  e.detail = std::move(detail);
  return e;
}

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

// The vendor a discovered participant announces (RTPS vendor ids: omg.org/dds/dds-rtps-vendor).
std::string vendor_name(const frtps::rtps::VendorId_t& v) {
  if (v[0] == 0x01 && v[1] == 0x0F) return "eProsima Fast DDS";
  if (v[0] == 0x01 && v[1] == 0x10) return "Eclipse Cyclone DDS";
  char buf[32];
  std::snprintf(buf, sizeof buf, "vendor %02x.%02x", v[0], v[1]);
  return buf;
}

std::string guid_text(const frtps::rtps::GUID_t& g) {
  std::ostringstream s;
  s << g;
  return s.str();
}

// The participant with the lower GUID initiates the handshake. Fast DDS 2.9.1 then always
// proposes DH+MODP-2048-256 and sends its public value as raw bytes; Cyclone 0.10.2 reads that
// value as a DER INTEGER and drops the request, so the handshake never completes
// (docs/security.md). Cyclone as initiator proposes ECDH, which works.
constexpr const char* kCycloneInteropHint =
    "known limitation of Fast DDS 2.9 <-> Cyclone DDS 0.10 security: this Fast DDS participant "
    "has the lower GUID, so it initiates the handshake with DH, which Cyclone rejects; give "
    "the Cyclone side the identity with the lower GUID prefix (deploy/security/README.md)";

// Feeds the discovery and authentication callbacks of a secure participant to the monitor.
class AuthenticationListener final : public dds::DomainParticipantListener {
 public:
  explicit AuthenticationListener(AuthenticationMonitor& monitor) : monitor_(monitor) {}

  void on_participant_discovery(dds::DomainParticipant* self,
                                frtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Status = frtps::rtps::ParticipantDiscoveryInfo;
    const auto& data = info.info;
    switch (info.status) {
      case Status::DISCOVERED_PARTICIPANT: {
        const std::string vendor = vendor_name(data.m_VendorId);
        monitor_.discovered({guid_text(data.m_guid),
                             "'" + data.m_participantName.to_string() + "' (" + vendor + ", " +
                                 guid_text(data.m_guid) + ")",
                             vendor == "Eclipse Cyclone DDS" && self->guid() < data.m_guid
                                 ? kCycloneInteropHint
                                 : ""});
        break;
      }
      case Status::REMOVED_PARTICIPANT:
      case Status::DROPPED_PARTICIPANT: monitor_.removed(guid_text(data.m_guid)); break;
      default: break;
    }
  }

  void onParticipantAuthentication(dds::DomainParticipant*,
                                   frtps::rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == frtps::rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT)
      monitor_.authenticated(guid_text(info.guid));
    else
      monitor_.refused(guid_text(info.guid));
  }

 private:
  AuthenticationMonitor& monitor_;
};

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

class Core {
 public:
  Core(const ParticipantConfig& c, EventHandler on_event)
      : shared_memory_(c.shared_memory), secure_(c.security.enabled) {
    if (secure_) {
      monitor_ = std::make_unique<AuthenticationMonitor>(c.security.authentication_timeout,
                                                         std::move(on_event));
      listener_ = std::make_unique<AuthenticationListener>(*monitor_);
    }
    auto* factory = dds::DomainParticipantFactory::get_instance();
    set_intraprocess(c.shared_memory);
    const auto domain = static_cast<dds::DomainId_t>(c.domain_id);
    if (!c.fastdds_profiles_file.empty()) {
      if (factory->load_XML_profiles_file(c.fastdds_profiles_file) != ReturnCode_t::RETCODE_OK)
        throw std::runtime_error("fastdds: cannot load XML profiles file '" +
                                 c.fastdds_profiles_file + "'");
      if (c.security.enabled) {
        // The profile's QoS plus our security properties.
        dds::DomainParticipantQos qos = factory->get_default_participant_qos();
        if (!c.fastdds_participant_profile.empty() &&
            factory->get_participant_qos_from_profile(c.fastdds_participant_profile, qos) !=
                ReturnCode_t::RETCODE_OK)
          throw std::runtime_error("fastdds: no participant profile '" +
                                   c.fastdds_participant_profile + "' in '" +
                                   c.fastdds_profiles_file + "'");
        add_security(qos, c.security);
        participant_ = factory->create_participant(domain, qos, listener_.get(), dds::StatusMask::none());
      } else if (c.fastdds_participant_profile.empty()) {
        participant_ = factory->create_participant(domain, factory->get_default_participant_qos(),
                                                   nullptr, dds::StatusMask::none());
      } else {
        participant_ = factory->create_participant_with_profile(
            domain, c.fastdds_participant_profile, nullptr, dds::StatusMask::none());
      }
      if (!participant_)
        throw std::runtime_error("fastdds: cannot create participant on domain " +
                                 std::to_string(c.domain_id) + " from profile '" +
                                 c.fastdds_participant_profile + "' of '" +
                                 c.fastdds_profiles_file + "'" + security_hint(c));
    } else {
      if (!c.fastdds_participant_profile.empty())
        throw std::invalid_argument("fastdds: participant profile '" +
                                    c.fastdds_participant_profile +
                                    "' given without a profiles file");
      dds::DomainParticipantQos qos = participant_qos(c);
      qos.wire_protocol().participant_id = participant_index(c);
      add_security(qos, c.security);
      participant_ = factory->create_participant(domain, qos, listener_.get(), dds::StatusMask::none());
      if (!participant_)
        throw std::runtime_error("fastdds: cannot create participant '" + c.name +
                                 "' on domain " + std::to_string(c.domain_id) +
                                 (c.loopback_only ? " (loopback only)" : "") + security_hint(c));
    }
    // No listeners and an empty mask above and here: on_data_available must reach the
    // DataReaderListener, not be consumed as on_data_on_readers by the subscriber.
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT, nullptr,
                                                dds::StatusMask::none());
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT, nullptr,
                                                  dds::StatusMask::none());
    if (!publisher_ || !subscriber_) {
      destroy();
      throw std::runtime_error("fastdds: cannot create publisher/subscriber on domain " +
                               std::to_string(c.domain_id));
    }
  }
  ~Core() { destroy(); }
  Core(const Core&) = delete;
  Core& operator=(const Core&) = delete;

  PeerAuthentication peer_authentication() const {
    return monitor_ ? monitor_->counts() : PeerAuthentication{};
  }
  dds::Publisher* publisher() const { return publisher_; }
  dds::Subscriber* subscriber() const { return subscriber_; }
  bool shared_memory() const { return shared_memory_; }
  // Appended to entity-creation errors: with access control on, a refused DataWriter or
  // DataReader is what a missing grant looks like.
  std::string denial_hint() const {
    return secure_ ? " (DDS Security on: is this topic granted in the permissions document?)" : "";
  }

  // One Topic per name; a second entity on the same name reuses it (same type required).
  template <class Plain>
  dds::Topic* acquire_topic(const std::string& name) {
    const std::string type_name(msgs::MessageTraits<Plain>::kTypeName);
    std::lock_guard<std::mutex> lock(mutex_);
    if (registered_.insert(type_name).second) {
      dds::TypeSupport type(new typename fastdds::DdsTypes<Plain>::TopicType());
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        registered_.erase(type_name);
        throw std::runtime_error("fastdds: cannot register type '" + type_name + "'");
      }
    }
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.topic->get_type_name() != type_name)
        throw std::runtime_error("fastdds: topic '" + name + "' already has type '" +
                                 it->second.topic->get_type_name() + "', not '" + type_name +
                                 "'");
      ++it->second.users;
      return it->second.topic;
    }
    dds::Topic* topic = participant_->create_topic(name, type_name, dds::TOPIC_QOS_DEFAULT,
                                                   nullptr, dds::StatusMask::none());
    if (!topic)
      throw std::runtime_error("fastdds: cannot create topic '" + name + "' of type '" +
                               type_name + "'" + denial_hint());
    topics_[name] = TopicUse{topic, 1};
    return topic;
  }

  void release_topic(const std::string& name) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it == topics_.end()) return;
    if (--it->second.users == 0) {
      participant_->delete_topic(it->second.topic);
      topics_.erase(it);
    }
  }

 private:
  struct TopicUse {
    dds::Topic* topic = nullptr;
    int users = 0;
  };

  void destroy() {
    if (!participant_) return;
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  bool shared_memory_;
  bool secure_;
  // Only with security; they outlive participant_ (deleted first, in destroy()).
  std::unique_ptr<AuthenticationMonitor> monitor_;
  std::unique_ptr<AuthenticationListener> listener_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, TopicUse> topics_;
  std::set<std::string> registered_;
};

// --- listeners ------------------------------------------------------------------------------

class WriterListener final : public dds::DataWriterListener {
 public:
  WriterListener(std::string topic, EventHandler handler)
      : topic_(std::move(topic)), handler_(std::move(handler)) {}

  void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
    matched_.store(s.current_count);
    emit(handler_, make_event(EventKind::kPublicationMatched, topic_, s.total_count,
                              s.total_count_change, s.current_count));
  }
  void on_offered_deadline_missed(dds::DataWriter*,
                                  const dds::OfferedDeadlineMissedStatus& s) override {
    emit(handler_, make_event(EventKind::kDeadlineMissed, topic_, s.total_count,
                              s.total_count_change, 0));
  }
  void on_offered_incompatible_qos(dds::DataWriter*,
                                   const dds::OfferedIncompatibleQosStatus& s) override {
    emit(handler_, make_event(EventKind::kIncompatibleQos, topic_, s.total_count,
                              s.total_count_change, 0, policy_name(s.last_policy_id)));
  }
  void on_liveliness_lost(dds::DataWriter*, const dds::LivelinessLostStatus& s) override {
    emit(handler_, make_event(EventKind::kLivelinessLost, topic_, s.total_count,
                              s.total_count_change, 0));
  }

  std::int32_t matched() const { return matched_.load(); }

 private:
  const std::string topic_;
  const EventHandler handler_;
  std::atomic<std::int32_t> matched_{0};
};

class ReaderListener final : public dds::DataReaderListener {
 public:
  ReaderListener(std::string topic, EventHandler handler)
      : topic_(std::move(topic)),
        handler_(std::move(handler)),
        data_event_(make_event(EventKind::kDataAvailable, topic_, 0, 0, 0)) {}

  // Hot path (1 kHz): the event is prebuilt so nothing is allocated here.
  void on_data_available(dds::DataReader*) override { emit(handler_, data_event_); }

  void on_subscription_matched(dds::DataReader*,
                               const dds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
    emit(handler_, make_event(EventKind::kSubscriptionMatched, topic_, s.total_count,
                              s.total_count_change, s.current_count));
  }
  void on_requested_deadline_missed(dds::DataReader*,
                                    const frtps::RequestedDeadlineMissedStatus& s) override {
    emit(handler_, make_event(EventKind::kDeadlineMissed, topic_, s.total_count,
                              s.total_count_change, 0));
  }
  void on_liveliness_changed(dds::DataReader*,
                             const frtps::LivelinessChangedStatus& s) override {
    emit(handler_, make_event(EventKind::kLivelinessChanged, topic_,
                              s.alive_count + s.not_alive_count, s.alive_count_change,
                              s.alive_count,
                              "alive " + std::to_string(s.alive_count) + ", not alive " +
                                  std::to_string(s.not_alive_count)));
  }
  void on_sample_rejected(dds::DataReader*, const frtps::SampleRejectedStatus& s) override {
    vendor_rejected_.store(s.total_count);
    emit(handler_, make_event(EventKind::kSampleRejected, topic_,
                              s.total_count + malformed_.load(), s.total_count_change, 0,
                              reject_reason(s.last_reason)));
  }
  void on_requested_incompatible_qos(dds::DataReader*,
                                     const dds::RequestedIncompatibleQosStatus& s) override {
    emit(handler_, make_event(EventKind::kIncompatibleQos, topic_, s.total_count,
                              s.total_count_change, 0, policy_name(s.last_policy_id)));
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& s) override {
    emit(handler_, make_event(EventKind::kSampleLost, topic_, s.total_count,
                              s.total_count_change, 0));
  }

  // Payloads that failed to deserialize, found by take(); reported as rejected samples.
  void on_malformed(std::int32_t count) {
    const auto total = malformed_.fetch_add(count) + count + vendor_rejected_.load();
    emit(handler_, make_event(EventKind::kSampleRejected, topic_, total, count, 0,
                              "malformed payload (deserialization failed)"));
  }

  std::int32_t matched() const { return matched_.load(); }

 private:
  const std::string topic_;
  const EventHandler handler_;
  const Event data_event_;
  std::atomic<std::int32_t> matched_{0};
  std::atomic<std::int32_t> vendor_rejected_{0};
  std::atomic<std::int32_t> malformed_{0};
};

// --- entities -------------------------------------------------------------------------------

template <class Plain>
class FastWriter final : public RawWriter {
 public:
  FastWriter(std::shared_ptr<Core> core, const std::string& topic, const Qos& qos,
             EventHandler on_event)
      : core_(std::move(core)), topic_name_(topic), listener_(topic, std::move(on_event)) {
    dds::Topic* t = core_->acquire_topic<Plain>(topic);
    writer_ = core_->publisher()->create_datawriter(
        t, writer_qos(core_->publisher(), qos, core_->shared_memory()), &listener_,
        dds::StatusMask::all());
    if (!writer_) {
      core_->release_topic(topic);
      throw std::runtime_error("fastdds: cannot create DataWriter on topic '" + topic +
                               "' (qos: " + describe(qos) + ")" + core_->denial_hint());
    }
  }
  ~FastWriter() override {
    core_->publisher()->delete_datawriter(writer_);
    core_->release_topic(topic_name_);
  }

  bool write(const void* sample) override {
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      fastdds::to_dds(*static_cast<const Plain*>(sample), dds_sample_);
      return writer_->write(&dds_sample_);
    } catch (...) {
      return false;
    }
  }
  std::int32_t matched_count() const override { return listener_.matched(); }

 private:
  std::shared_ptr<Core> core_;
  std::string topic_name_;
  WriterListener listener_;  // outlives writer_: deleted in the destructor body first
  dds::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  typename fastdds::DdsTypes<Plain>::Generated dds_sample_;
};

template <class Plain>
class FastReader final : public RawReader {
 public:
  FastReader(std::shared_ptr<Core> core, const std::string& topic, const Qos& qos,
             EventHandler on_event)
      : core_(std::move(core)), topic_name_(topic), listener_(topic, std::move(on_event)) {
    dds::Topic* t = core_->acquire_topic<Plain>(topic);
    reader_ = core_->subscriber()->create_datareader(
        t, reader_qos(core_->subscriber(), qos, core_->shared_memory()), &listener_,
        dds::StatusMask::all());
    if (!reader_) {
      core_->release_topic(topic);
      throw std::runtime_error("fastdds: cannot create DataReader on topic '" + topic +
                               "' (qos: " + describe(qos) + ")" + core_->denial_hint());
    }
  }
  ~FastReader() override {
    core_->subscriber()->delete_datareader(reader_);
    core_->release_topic(topic_name_);
  }

  bool take(void* sample, SampleInfo* info) override {
    try {
      std::lock_guard<std::mutex> lock(mutex_);
      for (;;) {
        auto& record = fastdds::deserialize_record();
        record = fastdds::DeserializeRecord{};
        const ReturnCode_t rc = reader_->take_next_sample(&dds_sample_, &dds_info_);
        if (record.failures > 0) listener_.on_malformed(record.failures);
        if (rc != ReturnCode_t::RETCODE_OK) return false;
        if (!dds_info_.valid_data || !record.last_ok) continue;
        fastdds::from_dds(dds_sample_, *static_cast<Plain*>(sample));
        if (info) {
          info->writer_id = hash_handle(dds_info_.publication_handle);
          info->source_stamp_ns = dds_info_.source_timestamp.to_ns();
          info->receive_stamp_ns = steady_ns();
        }
        return true;
      }
    } catch (...) {
      return false;
    }
  }
  std::int32_t matched_count() const override { return listener_.matched(); }

 private:
  std::shared_ptr<Core> core_;
  std::string topic_name_;
  ReaderListener listener_;
  dds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  // Preallocated: take() neither allocates a sample nor a SampleInfo.
  typename fastdds::DdsTypes<Plain>::Generated dds_sample_;
  dds::SampleInfo dds_info_;
};

class FastParticipant final : public Participant {
 public:
  FastParticipant(const ParticipantConfig& c, EventHandler on_event)
      : core_(std::make_shared<Core>(c, std::move(on_event))) {}
  Vendor vendor() const override { return Vendor::kFastDds; }
  PeerAuthentication peer_authentication() const override { return core_->peer_authentication(); }

 protected:
  std::unique_ptr<RawWriter> make_writer(MessageKind kind, const std::string& topic,
                                         const Qos& qos, EventHandler on_event) override {
    switch (kind) {
      case MessageKind::kReference:
        return std::make_unique<FastWriter<msgs::Reference>>(core_, topic, qos, std::move(on_event));
      case MessageKind::kFeedback:
        return std::make_unique<FastWriter<msgs::Feedback>>(core_, topic, qos, std::move(on_event));
      case MessageKind::kVehicleState:
        return std::make_unique<FastWriter<msgs::VehicleState>>(core_, topic, qos,
                                                               std::move(on_event));
      case MessageKind::kPing:
        return std::make_unique<FastWriter<msgs::Ping>>(core_, topic, qos, std::move(on_event));
    }
    throw std::invalid_argument("fastdds: unknown message kind for topic '" + topic + "'");
  }
  std::unique_ptr<RawReader> make_reader(MessageKind kind, const std::string& topic,
                                         const Qos& qos, EventHandler on_event) override {
    switch (kind) {
      case MessageKind::kReference:
        return std::make_unique<FastReader<msgs::Reference>>(core_, topic, qos, std::move(on_event));
      case MessageKind::kFeedback:
        return std::make_unique<FastReader<msgs::Feedback>>(core_, topic, qos, std::move(on_event));
      case MessageKind::kVehicleState:
        return std::make_unique<FastReader<msgs::VehicleState>>(core_, topic, qos,
                                                               std::move(on_event));
      case MessageKind::kPing:
        return std::make_unique<FastReader<msgs::Ping>>(core_, topic, qos, std::move(on_event));
    }
    throw std::invalid_argument("fastdds: unknown message kind for topic '" + topic + "'");
  }

 private:
  std::shared_ptr<Core> core_;
};

}  // namespace

std::unique_ptr<Participant> make_fastdds_participant(const ParticipantConfig& config,
                                                      EventHandler on_event) {
  return std::make_unique<FastParticipant>(config, std::move(on_event));
}

}  // namespace teleop::transport
