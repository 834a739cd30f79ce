#pragma once
// Conversion between the plain message structs (msgs/messages.hpp) and the C structs idlc
// generates from idl/teleop_msgs.idl, built from each message's field list
// (cyclonedds_fields.hpp). Private to this folder (it includes the generated Cyclone header);
// allocation-free, because every message is fixed-size.

#include "cyclonedds/teleop_msgs.h"
#include "msgs/messages.hpp"
#include "transport/cyclonedds/cyclonedds_fields.hpp"

namespace teleop::transport::cyclonedds {

TELEOP_CYCLONEDDS_CONVERTER(msgs::SampleHeader, teleop_msgs_SampleHeader, TELEOP_MSGS_SAMPLE_HEADER_FIELDS);
TELEOP_CYCLONEDDS_CONVERTER(msgs::Reference, teleop_msgs_Reference, TELEOP_MSGS_REFERENCE_FIELDS);
TELEOP_CYCLONEDDS_CONVERTER(msgs::Feedback, teleop_msgs_Feedback, TELEOP_MSGS_FEEDBACK_FIELDS);
TELEOP_CYCLONEDDS_CONVERTER(msgs::VehicleState, teleop_msgs_VehicleState, TELEOP_MSGS_VEHICLE_STATE_FIELDS);
TELEOP_CYCLONEDDS_CONVERTER(msgs::Ping, teleop_msgs_Ping, TELEOP_MSGS_PING_FIELDS);

// Generated type and descriptor of each plain message.
template <class T>
struct DdsType;
template <>
struct DdsType<msgs::Reference> {
  using type = teleop_msgs_Reference;
  static const dds_topic_descriptor_t* descriptor() { return &teleop_msgs_Reference_desc; }
};
template <>
struct DdsType<msgs::Feedback> {
  using type = teleop_msgs_Feedback;
  static const dds_topic_descriptor_t* descriptor() { return &teleop_msgs_Feedback_desc; }
};
template <>
struct DdsType<msgs::VehicleState> {
  using type = teleop_msgs_VehicleState;
  static const dds_topic_descriptor_t* descriptor() { return &teleop_msgs_VehicleState_desc; }
};
template <>
struct DdsType<msgs::Ping> {
  using type = teleop_msgs_Ping;
  static const dds_topic_descriptor_t* descriptor() { return &teleop_msgs_Ping_desc; }
};

}  // namespace teleop::transport::cyclonedds
