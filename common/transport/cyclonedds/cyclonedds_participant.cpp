// Cyclone DDS 0.10 backend over the C API (Debian ships no C++ binding).
//
// Lifetimes: a process-wide registry creates each DDS domain explicitly with our XML
// (dds_create_domain) and deletes it when its last participant of ours goes. Each writer and
// reader owns its listener context; dds_delete() of the entity waits for a running listener
// call to finish, so the context is freed only after the entity is gone.

#include "transport/cyclonedds/cyclonedds_participant.hpp"

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "dds/dds.h"
#include "transport/cyclonedds/cyclonedds_convert.hpp"
#include "transport/cyclonedds/cyclonedds_xml.hpp"

namespace teleop::transport {
namespace {

using cyclonedds::DdsType;

[[noreturn]] void fail(const std::string& what, dds_return_t rc) {
  throw std::runtime_error("cyclonedds: " + what + " failed: " + dds_strretcode(rc) + " (" +
                           std::to_string(rc) + ")");
}

dds_duration_t to_dds_duration(const std::optional<Nanos>& d) {
  return d ? static_cast<dds_duration_t>(d->count()) : DDS_INFINITY;
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

const char* policy_name(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID: return "durability";
    case DDS_PRESENTATION_QOS_POLICY_ID: return "presentation";
    case DDS_DEADLINE_QOS_POLICY_ID: return "deadline";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID: return "latency_budget";
    case DDS_OWNERSHIP_QOS_POLICY_ID: return "ownership";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "liveliness";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "reliability";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID: return "destination_order";
    case DDS_HISTORY_QOS_POLICY_ID: return "history";
    case DDS_RESOURCELIMITS_QOS_POLICY_ID: return "resource_limits";
    case DDS_PARTITION_QOS_POLICY_ID: return "partition";
    case DDS_LIFESPAN_QOS_POLICY_ID: return "lifespan";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "type_consistency";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "data_representation";
    default: return "policy";
  }
}

const char* rejected_reason(dds_sample_rejected_status_kind k) {
  switch (k) {
    case DDS_NOT_REJECTED: return "not_rejected";
    case DDS_REJECTED_BY_INSTANCES_LIMIT: return "instances_limit";
    case DDS_REJECTED_BY_SAMPLES_LIMIT: return "samples_limit";
    case DDS_REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT: return "samples_per_instance_limit";
  }
  return "unknown";
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;
struct ListenerDeleter {
  void operator()(dds_listener_t* l) const { dds_delete_listener(l); }
};
using ListenerPtr = std::unique_ptr<dds_listener_t, ListenerDeleter>;

// Every neutral policy, explicitly, on both sides: Cyclone's defaults (e.g. reliable readers
// with a 100 ms max blocking time) are not what the neutral Qos means. The reliable
// heartbeat period has no per-writer setting in Cyclone 0.10: it is the domain's
// Internal/HeartbeatInterval (cyclonedds_xml.hpp).
QosPtr make_qos(const Qos& q) {
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(qos.get(),
                       q.reliability == Reliability::kReliable ? DDS_RELIABILITY_RELIABLE
                                                               : DDS_RELIABILITY_BEST_EFFORT,
                       static_cast<dds_duration_t>(q.max_blocking_time.count()));
  dds_qset_durability(qos.get(), q.durability == Durability::kTransientLocal
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
  if (q.history == HistoryKind::kKeepLast)
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, q.depth);
  else
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  // Cyclone keeps a transient-local writer's history for late joiners per the
  // durability_service history (default KEEP_LAST 1), not per the history policy: make them
  // the same so TRANSIENT_LOCAL replays what the neutral history says.
  if (q.history == HistoryKind::kKeepLast)
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, q.depth,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  else
    dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  dds_qset_deadline(qos.get(), to_dds_duration(q.deadline));
  dds_qset_lifespan(qos.get(), to_dds_duration(q.lifespan));
  dds_liveliness_kind_t kind = DDS_LIVELINESS_AUTOMATIC;
  if (q.liveliness == LivelinessKind::kManualByParticipant)
    kind = DDS_LIVELINESS_MANUAL_BY_PARTICIPANT;
  else if (q.liveliness == LivelinessKind::kManualByTopic)
    kind = DDS_LIVELINESS_MANUAL_BY_TOPIC;
  dds_qset_liveliness(qos.get(), kind, to_dds_duration(q.liveliness_lease));
  return qos;
}

// --- events ----------------------------------------------------------------------------------

// What a Cyclone listener thread needs to call our handler. data_available fires at the
// sample rate, so its Event is built once and passed by reference (no allocation per call).
struct ListenerContext {
  ListenerContext(EventHandler h, const std::string& topic_name)
      : handler(std::move(h)), topic(topic_name) {
    data_available.kind = EventKind::kDataAvailable;
    data_available.topic = topic;
  }
  void emit(const Event& e) noexcept {
    if (!handler) return;
    try {
      handler(e);
    } catch (...) {
      // A handler must not throw (events.hpp); never let it unwind into Cyclone's C thread.
    }
  }
  Event make(EventKind kind, std::uint32_t total, std::int32_t change) const {
    Event e;
    e.kind = kind;
    e.topic = topic;
    e.total_count = static_cast<std::int32_t>(total);
    e.total_count_change = change;
    return e;
  }

  EventHandler handler;
  std::string topic;
  Event data_available;
};

ListenerContext* ctx_of(void* arg) { return static_cast<ListenerContext*>(arg); }

void on_data_available(dds_entity_t, void* arg) {
  auto* c = ctx_of(arg);
  c->emit(c->data_available);
}
void on_requested_deadline_missed(dds_entity_t, const dds_requested_deadline_missed_status_t s,
                                  void* arg) {
  auto* c = ctx_of(arg);
  c->emit(c->make(EventKind::kDeadlineMissed, s.total_count, s.total_count_change));
}
void on_offered_deadline_missed(dds_entity_t, const dds_offered_deadline_missed_status_t s,
                                void* arg) {
  auto* c = ctx_of(arg);
  c->emit(c->make(EventKind::kDeadlineMissed, s.total_count, s.total_count_change));
}
void on_liveliness_changed(dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
  auto* c = ctx_of(arg);
  Event e = c->make(EventKind::kLivelinessChanged, s.alive_count + s.not_alive_count,
                    s.alive_count_change);
  e.current_count = static_cast<std::int32_t>(s.alive_count);
  e.detail = "alive " + std::to_string(s.alive_count) + ", not alive " +
             std::to_string(s.not_alive_count);
  c->emit(e);
}
void on_liveliness_lost(dds_entity_t, const dds_liveliness_lost_status_t s, void* arg) {
  auto* c = ctx_of(arg);
  c->emit(c->make(EventKind::kLivelinessLost, s.total_count, s.total_count_change));
}
void on_publication_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
  auto* c = ctx_of(arg);
  Event e = c->make(EventKind::kPublicationMatched, s.total_count, s.current_count_change);
  e.current_count = static_cast<std::int32_t>(s.current_count);
  c->emit(e);
}
void on_subscription_matched(dds_entity_t, const dds_subscription_matched_status_t s,
                             void* arg) {
  auto* c = ctx_of(arg);
  Event e = c->make(EventKind::kSubscriptionMatched, s.total_count, s.current_count_change);
  e.current_count = static_cast<std::int32_t>(s.current_count);
  c->emit(e);
}
void on_requested_incompatible_qos(dds_entity_t, const dds_requested_incompatible_qos_status_t s,
                                   void* arg) {
  auto* c = ctx_of(arg);
  Event e = c->make(EventKind::kIncompatibleQos, s.total_count, s.total_count_change);
  const auto id = static_cast<dds_qos_policy_id_t>(s.last_policy_id);
  e.detail = std::string("requested ") + policy_name(id) + " (policy id " +
             std::to_string(s.last_policy_id) + ")";
  c->emit(e);
}
void on_offered_incompatible_qos(dds_entity_t, const dds_offered_incompatible_qos_status_t s,
                                 void* arg) {
  auto* c = ctx_of(arg);
  Event e = c->make(EventKind::kIncompatibleQos, s.total_count, s.total_count_change);
  const auto id = static_cast<dds_qos_policy_id_t>(s.last_policy_id);
  e.detail = std::string("offered ") + policy_name(id) + " (policy id " +
             std::to_string(s.last_policy_id) + ")";
  c->emit(e);
}
void on_sample_lost(dds_entity_t, const dds_sample_lost_status_t s, void* arg) {
  auto* c = ctx_of(arg);
  c->emit(c->make(EventKind::kSampleLost, s.total_count, s.total_count_change));
}
void on_sample_rejected(dds_entity_t, const dds_sample_rejected_status_t s, void* arg) {
  auto* c = ctx_of(arg);
  Event e = c->make(EventKind::kSampleRejected, s.total_count, s.total_count_change);
  e.detail = rejected_reason(s.last_reason);
  c->emit(e);
}

// Passed to dds_create_writer/reader: Cyclone 0.10.2 may miss events on a listener set later.
ListenerPtr writer_listener(ListenerContext* ctx) {
  ListenerPtr l(dds_create_listener(ctx));
  dds_lset_offered_deadline_missed(l.get(), on_offered_deadline_missed);
  dds_lset_liveliness_lost(l.get(), on_liveliness_lost);
  dds_lset_publication_matched(l.get(), on_publication_matched);
  dds_lset_offered_incompatible_qos(l.get(), on_offered_incompatible_qos);
  return l;
}
ListenerPtr reader_listener(ListenerContext* ctx) {
  ListenerPtr l(dds_create_listener(ctx));
  dds_lset_data_available(l.get(), on_data_available);
  dds_lset_requested_deadline_missed(l.get(), on_requested_deadline_missed);
  dds_lset_liveliness_changed(l.get(), on_liveliness_changed);
  dds_lset_subscription_matched(l.get(), on_subscription_matched);
  dds_lset_requested_incompatible_qos(l.get(), on_requested_incompatible_qos);
  dds_lset_sample_lost(l.get(), on_sample_lost);
  dds_lset_sample_rejected(l.get(), on_sample_rejected);
  return l;
}

// --- writer / reader ---------------------------------------------------------------------------

template <class T>
class CycloneWriter final : public RawWriter {
 public:
  CycloneWriter(dds_entity_t participant, dds_entity_t topic, const std::string& topic_name,
                const Qos& qos, EventHandler on_event)
      : context_(std::make_unique<ListenerContext>(std::move(on_event), topic_name)) {
    const QosPtr dds_qos = make_qos(qos);
    const ListenerPtr listener = writer_listener(context_.get());
    writer_ = dds_create_writer(participant, topic, dds_qos.get(), listener.get());
    if (writer_ < 0) fail("create writer on topic '" + topic_name + "'", writer_);
  }
  ~CycloneWriter() override { dds_delete(writer_); }

  bool write(const void* sample) override {
    // Fixed-size generated struct on the stack: no heap, and safe from any thread.
    typename DdsType<T>::type out{};
    cyclonedds::to_dds(*static_cast<const T*>(sample), out);
    return dds_write(writer_, &out) == DDS_RETCODE_OK;
  }

  std::int32_t matched_count() const override {
    dds_publication_matched_status_t s{};
    if (dds_get_publication_matched_status(writer_, &s) != DDS_RETCODE_OK) return 0;
    return static_cast<std::int32_t>(s.current_count);
  }

 private:
  std::unique_ptr<ListenerContext> context_;  // outlives writer_ (deleted in the destructor)
  dds_entity_t writer_ = 0;
};

template <class T>
class CycloneReader final : public RawReader {
 public:
  CycloneReader(dds_entity_t participant, dds_entity_t topic, const std::string& topic_name,
                const Qos& qos, EventHandler on_event)
      : context_(std::make_unique<ListenerContext>(std::move(on_event), topic_name)) {
    const QosPtr dds_qos = make_qos(qos);
    const ListenerPtr listener = reader_listener(context_.get());
    reader_ = dds_create_reader(participant, topic, dds_qos.get(), listener.get());
    if (reader_ < 0) fail("create reader on topic '" + topic_name + "'", reader_);
  }
  ~CycloneReader() override { dds_delete(reader_); }

  bool take(void* sample, SampleInfo* info) override {
    // dds_take copies into a caller buffer when buf[0] is non-null (no loan, no heap for
    // these fixed-size types).
    typename DdsType<T>::type in;
    void* buf[1] = {&in};
    dds_sample_info_t si;
    for (;;) {
      const dds_return_t n = dds_take(reader_, buf, &si, 1, 1);
      if (n <= 0) return false;
      if (!si.valid_data) continue;  // instance state change (e.g. writer gone): no payload
      cyclonedds::from_dds(in, *static_cast<T*>(sample));
      if (info) {
        info->writer_id = si.publication_handle;
        info->source_stamp_ns = si.source_timestamp;
        info->receive_stamp_ns = steady_ns();
      }
      return true;
    }
  }

  std::int32_t matched_count() const override {
    dds_subscription_matched_status_t s{};
    if (dds_get_subscription_matched_status(reader_, &s) != DDS_RETCODE_OK) return 0;
    return static_cast<std::int32_t>(s.current_count);
  }

 private:
  std::unique_ptr<ListenerContext> context_;  // outlives reader_ (deleted in the destructor)
  dds_entity_t reader_ = 0;
};

// --- domains ---------------------------------------------------------------------------------

// Cyclone has one configuration per domain per process. We create each domain explicitly
// (so our XML, not CYCLONEDDS_URI, applies) and count our participants in it; deleting a
// domain would delete every participant in it, so only the last one out deletes it.
class DomainRegistry {
 public:
  static DomainRegistry& instance() {
    static DomainRegistry registry;
    return registry;
  }

  // `config`: the participant's, for the slot check when the domain is created here.
  void acquire(dds_domainid_t id, const std::string& xml, const ParticipantConfig& config) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(id);
    if (it != domains_.end()) {
      if (it->second.owned && it->second.xml != xml)
        throw std::invalid_argument(
            "cyclonedds: domain " + std::to_string(id) +
            " already exists in this process with a different configuration (Cyclone has one "
            "configuration per domain per process)");
      ++it->second.users;
      return;
    }
    // Cyclone's own refusal is a bare "Failed to find a free participant index".
    const auto slot_taken = [&] {
      return unicast_discovery(config) &&
             !free_participant_index(config.domain_id, participant_slots(config.max_pairs));
    };
    if (slot_taken()) throw std::runtime_error(slots_exhausted(config.domain_id, config.max_pairs));
    Entry e;
    e.xml = xml;
    const dds_entity_t domain = dds_create_domain(id, xml.c_str());
    if (domain < 0 && slot_taken()) throw std::runtime_error(slots_exhausted(config.domain_id, config.max_pairs));
    if (domain >= 0) {
      e.handle = domain;
      e.owned = true;
    } else if (domain != DDS_RETCODE_PRECONDITION_NOT_MET) {
      // Someone else in this process created it (e.g. implicitly): it keeps its config.
      fail("create domain " + std::to_string(id) + " with config " + xml, domain);
    }
    domains_.emplace(id, e);
  }

  void release(dds_domainid_t id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = domains_.find(id);
    if (it == domains_.end()) return;
    if (--it->second.users > 0) return;
    if (it->second.owned) dds_delete(it->second.handle);
    domains_.erase(it);
  }

 private:
  struct Entry {
    dds_entity_t handle = 0;
    bool owned = false;
    int users = 1;
    std::string xml;
  };
  std::mutex mutex_;
  std::map<dds_domainid_t, Entry> domains_;
};

// --- participant -----------------------------------------------------------------------------

class CycloneParticipant final : public Participant {
 public:
  explicit CycloneParticipant(const ParticipantConfig& config) : domain_id_(config.domain_id) {
    const std::string xml = cyclonedds::domain_config(config);
    DomainRegistry::instance().acquire(domain_id_, xml, config);
    QosPtr qos(dds_create_qos());
    dds_qset_entity_name(qos.get(), config.name.c_str());
    participant_ = dds_create_participant(domain_id_, qos.get(), nullptr);
    if (participant_ < 0) {
      DomainRegistry::instance().release(domain_id_);
      fail("create participant '" + config.name + "' in domain " + std::to_string(domain_id_),
           participant_);
    }
  }

  ~CycloneParticipant() override {
    dds_delete(participant_);  // deletes its topics and any writer/reader still alive
    DomainRegistry::instance().release(domain_id_);
  }

  Vendor vendor() const override { return Vendor::kCycloneDds; }

 protected:
  std::unique_ptr<RawWriter> make_writer(MessageKind kind, const std::string& topic,
                                         const Qos& qos, EventHandler on_event) override {
    switch (kind) {
      case MessageKind::kReference: return writer<msgs::Reference>(topic, qos, on_event);
      case MessageKind::kFeedback: return writer<msgs::Feedback>(topic, qos, on_event);
      case MessageKind::kVehicleState: return writer<msgs::VehicleState>(topic, qos, on_event);
      case MessageKind::kPing: return writer<msgs::Ping>(topic, qos, on_event);
    }
    throw std::invalid_argument("cyclonedds: unknown message kind for topic '" + topic + "'");
  }

  std::unique_ptr<RawReader> make_reader(MessageKind kind, const std::string& topic,
                                         const Qos& qos, EventHandler on_event) override {
    switch (kind) {
      case MessageKind::kReference: return reader<msgs::Reference>(topic, qos, on_event);
      case MessageKind::kFeedback: return reader<msgs::Feedback>(topic, qos, on_event);
      case MessageKind::kVehicleState: return reader<msgs::VehicleState>(topic, qos, on_event);
      case MessageKind::kPing: return reader<msgs::Ping>(topic, qos, on_event);
    }
    throw std::invalid_argument("cyclonedds: unknown message kind for topic '" + topic + "'");
  }

 private:
  template <class T>
  std::unique_ptr<RawWriter> writer(const std::string& topic, const Qos& qos,
                                    EventHandler& on_event) {
    const dds_entity_t t = topic_for<T>(topic);
    return std::make_unique<CycloneWriter<T>>(participant_, t, topic, qos, std::move(on_event));
  }
  template <class T>
  std::unique_ptr<RawReader> reader(const std::string& topic, const Qos& qos,
                                    EventHandler& on_event) {
    const dds_entity_t t = topic_for<T>(topic);
    return std::make_unique<CycloneReader<T>>(participant_, t, topic, qos, std::move(on_event));
  }

  // One topic entity per name per participant, shared by its writers and readers.
  template <class T>
  dds_entity_t topic_for(const std::string& name) {
    const std::string type_name(msgs::MessageTraits<T>::kTypeName);
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.type_name != type_name)
        throw std::invalid_argument("cyclonedds: topic '" + name + "' is already used with type " +
                                    it->second.type_name + " in this participant, not " +
                                    type_name);
      return it->second.handle;
    }
    const dds_entity_t t =
        dds_create_topic(participant_, DdsType<T>::descriptor(), name.c_str(), nullptr, nullptr);
    if (t < 0) fail("create topic '" + name + "' of type " + type_name, t);
    topics_.emplace(name, TopicEntry{t, type_name});
    return t;
  }

  struct TopicEntry {
    dds_entity_t handle;
    std::string type_name;
  };

  dds_domainid_t domain_id_;
  dds_entity_t participant_ = 0;
  std::mutex mutex_;
  std::map<std::string, TopicEntry> topics_;
};

}  // namespace

std::unique_ptr<Participant> make_cyclonedds_participant(const ParticipantConfig& config) {
  return std::make_unique<CycloneParticipant>(config);
}

}  // namespace teleop::transport
