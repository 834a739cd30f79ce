#include "transport/fastdds/fastdds_listeners.hpp"

#include <cstdio>
#include <sstream>

namespace teleop::transport::fastdds {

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

void emit(const EventHandler& handler, const Event& e) {
  if (!handler) return;
  try {
    handler(e);
  } catch (...) {
  }
}

Event make_event(EventKind kind, const std::string& topic, std::int32_t total,
                 std::int32_t change, std::int32_t current, std::string detail) {
  Event e;
  e.kind = kind;
  e.topic = topic;
  e.total_count = total;
  e.total_count_change = change;
  e.current_count = current;
  e.detail = std::move(detail);
  return e;
}

}  // namespace teleop::transport::fastdds
