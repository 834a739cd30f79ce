// Fast DDS 2.9.1 backend: one DomainParticipant per teleop Participant, one Topic per name,
// every neutral QoS policy applied explicitly, listeners attached at creation.
//
// Lifetime: writers and readers hold a shared_ptr to the participant core, so the vendor
// participant is deleted only after its last entity, whatever order the user destroys them.

#include "transport/fastdds/fastdds_participant.hpp"

#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "transport/fastdds/fastdds_listeners.hpp"
#include "transport/fastdds/fastdds_qos.hpp"
#include "transport/fastdds/fastdds_types.hpp"

namespace teleop::transport {
namespace {

namespace dds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;
using frtps::types::ReturnCode_t;
using namespace fastdds;  // this backend's QoS builders and listeners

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
    if (!c.fastdds_profiles_file.empty())
      create_from_profiles(c, factory);
    else
      create_from_config(c, factory);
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

  // The participant as the user's XML profiles define it (with our security properties
  // added when security is on).
  void create_from_profiles(const ParticipantConfig& c, dds::DomainParticipantFactory* factory) {
    const auto domain = static_cast<dds::DomainId_t>(c.domain_id);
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
  }

  // The participant from the neutral config alone (participant_qos()).
  void create_from_config(const ParticipantConfig& c, dds::DomainParticipantFactory* factory) {
    const auto domain = static_cast<dds::DomainId_t>(c.domain_id);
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
