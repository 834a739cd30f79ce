#pragma once
// The Fast DDS listeners of one participant and its entities: vendor callbacks become neutral
// Events (a throwing user handler never unwinds into Fast DDS). Only this folder uses it.

#include <atomic>
#include <cstdint>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "transport/peer_authentication.hpp"
#include "transport/transport.hpp"

namespace teleop::transport::fastdds {

namespace dds = eprosima::fastdds::dds;
namespace frtps = eprosima::fastrtps;

std::string policy_name(dds::QosPolicyId_t id);
std::string reject_reason(dds::SampleRejectedStatusKind k);
// The vendor a discovered participant announces (RTPS vendor ids: omg.org/dds/dds-rtps-vendor).
std::string vendor_name(const frtps::rtps::VendorId_t& v);
std::string guid_text(const frtps::rtps::GUID_t& g);
// Calls the user handler on a vendor thread; a throwing handler must not unwind into
// Fast DDS.
void emit(const EventHandler& handler, const Event& e);
Event make_event(EventKind kind, const std::string& topic, std::int32_t total,
                 std::int32_t change, std::int32_t current, std::string detail = {});

// The participant with the lower GUID initiates the handshake. Fast DDS 2.9.1 then always
// proposes DH+MODP-2048-256 and sends its public value as raw bytes; Cyclone 0.10.2 reads that
// value as a DER INTEGER and drops the request, so the handshake never completes
// (docs/security.md). Cyclone as initiator proposes ECDH, which works.
inline constexpr const char* kCycloneInteropHint =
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

}  // namespace teleop::transport::fastdds
