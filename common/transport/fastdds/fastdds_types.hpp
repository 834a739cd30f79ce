#pragma once
// Fast DDS side of the message types: TopicDataTypes that survive malformed payloads, and the
// field-by-field conversion between the plain structs (msgs/messages.hpp) and the types
// fastddsgen generated from idl/teleop_msgs.idl. Private to the fastdds backend folder.
//
// Why the safe types: fastddsgen 2.3.0's deserialize() catches only NotEnoughMemoryException,
// so a payload whose encapsulation is invalid (fastcdr throws BadParamException) escapes into
// Fast DDS and aborts the process. The safe type catches everything and returns false.
// Measured with Debian's 2.9.1 (common/transport/test/fastdds/rogue_test.cpp): on false,
// DataReader::take_next_sample() drops that change and goes on to the next one, returning
// RETCODE_NO_DATA if none is left, and never reports it (no sample-rejected status). So the
// safe type also counts its failures in thread-local state, which the backend's take()
// reads right after the call (deserialize runs synchronously on the taking thread) to report
// them as rejected samples. It also records whether the *last* deserialization succeeded, so
// a Fast DDS that returned the failed sample itself (as later versions' code paths may) would
// still never hand it to the application.

#include <cstdint>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include "msgs/messages.hpp"
#include "teleop_msgsPubSubTypes.h"

namespace teleop::transport::fastdds {

// Per-thread record of SafePubSubType::deserialize calls; reset by the caller before a take.
struct DeserializeRecord {
  int failures = 0;
  bool last_ok = true;
};
DeserializeRecord& deserialize_record();

template <class Generated>
class SafePubSubType final : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = Generated::deserialize(payload, data);
    } catch (...) {
      ok = false;
    }
    auto& record = deserialize_record();
    record.last_ok = ok;
    if (!ok) ++record.failures;
    return ok;
  }
};

using SafeReferenceType = SafePubSubType<teleop_msgs::ReferencePubSubType>;
using SafeFeedbackType = SafePubSubType<teleop_msgs::FeedbackPubSubType>;
using SafeVehicleStateType = SafePubSubType<teleop_msgs::VehicleStatePubSubType>;
using SafePingType = SafePubSubType<teleop_msgs::PingPubSubType>;

// Field-by-field conversion, built from each message's field list (fastdds_fields.hpp); no
// allocation.
void to_dds(const msgs::Reference& in, teleop_msgs::Reference& out);
void to_dds(const msgs::Feedback& in, teleop_msgs::Feedback& out);
void to_dds(const msgs::VehicleState& in, teleop_msgs::VehicleState& out);
void to_dds(const msgs::Ping& in, teleop_msgs::Ping& out);
void from_dds(const teleop_msgs::Reference& in, msgs::Reference& out);
void from_dds(const teleop_msgs::Feedback& in, msgs::Feedback& out);
void from_dds(const teleop_msgs::VehicleState& in, msgs::VehicleState& out);
void from_dds(const teleop_msgs::Ping& in, msgs::Ping& out);

// Maps plain struct <-> generated type and its safe TopicDataType.
template <class Plain>
struct DdsTypes;
template <>
struct DdsTypes<msgs::Reference> {
  using Generated = teleop_msgs::Reference;
  using TopicType = SafeReferenceType;
};
template <>
struct DdsTypes<msgs::Feedback> {
  using Generated = teleop_msgs::Feedback;
  using TopicType = SafeFeedbackType;
};
template <>
struct DdsTypes<msgs::VehicleState> {
  using Generated = teleop_msgs::VehicleState;
  using TopicType = SafeVehicleStateType;
};
template <>
struct DdsTypes<msgs::Ping> {
  using Generated = teleop_msgs::Ping;
  using TopicType = SafePingType;
};

}  // namespace teleop::transport::fastdds
