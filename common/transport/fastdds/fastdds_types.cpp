#include "transport/fastdds/fastdds_types.hpp"

#include "transport/fastdds/fastdds_fields.hpp"

namespace teleop::transport::fastdds {

DeserializeRecord& deserialize_record() {
  thread_local DeserializeRecord record;
  return record;
}

TELEOP_FASTDDS_CONVERTER(msgs::SampleHeader, teleop_msgs::SampleHeader, TELEOP_MSGS_SAMPLE_HEADER_FIELDS);
TELEOP_FASTDDS_CONVERTER(msgs::Reference, teleop_msgs::Reference, TELEOP_MSGS_REFERENCE_FIELDS);
TELEOP_FASTDDS_CONVERTER(msgs::Feedback, teleop_msgs::Feedback, TELEOP_MSGS_FEEDBACK_FIELDS);
TELEOP_FASTDDS_CONVERTER(msgs::VehicleState, teleop_msgs::VehicleState, TELEOP_MSGS_VEHICLE_STATE_FIELDS);
TELEOP_FASTDDS_CONVERTER(msgs::Ping, teleop_msgs::Ping, TELEOP_MSGS_PING_FIELDS);

#define TELEOP_FASTDDS_CONVERT_BOTH_WAYS(Plain, Gen)                                                   \
  void to_dds(const Plain& in, Gen& out) { Converter<Plain>::to_dds(in, out); }   \
  void from_dds(const Gen& in, Plain& out) { Converter<Plain>::from_dds(in, out); }
TELEOP_FASTDDS_CONVERT_BOTH_WAYS(msgs::Reference, teleop_msgs::Reference)
TELEOP_FASTDDS_CONVERT_BOTH_WAYS(msgs::Feedback, teleop_msgs::Feedback)
TELEOP_FASTDDS_CONVERT_BOTH_WAYS(msgs::VehicleState, teleop_msgs::VehicleState)
TELEOP_FASTDDS_CONVERT_BOTH_WAYS(msgs::Ping, teleop_msgs::Ping)
#undef TELEOP_FASTDDS_CONVERT_BOTH_WAYS

}  // namespace teleop::transport::fastdds
