#include "transport/fastdds/fastdds_types.hpp"

namespace teleop::transport::fastdds {

DeserializeRecord& deserialize_record() {
  thread_local DeserializeRecord record;
  return record;
}

namespace {

void to_dds(const msgs::SampleHeader& in, teleop_msgs::SampleHeader& out) {
  out.vehicle_id(in.vehicle_id);
  out.sequence_number(in.sequence_number);
  out.stamp_ns(in.stamp_ns);
}

void from_dds(const teleop_msgs::SampleHeader& in, msgs::SampleHeader& out) {
  out.vehicle_id = in.vehicle_id();
  out.sequence_number = in.sequence_number();
  out.stamp_ns = in.stamp_ns();
}

// The wire carries the mode as a plain octet; out-of-range values are passed through so the
// application's validation sees (and rejects) them instead of the transport hiding them.
msgs::Mode mode_from_dds(std::uint8_t m) { return static_cast<msgs::Mode>(m); }
std::uint8_t mode_to_dds(msgs::Mode m) { return static_cast<std::uint8_t>(m); }

}  // namespace

void to_dds(const msgs::Reference& in, teleop_msgs::Reference& out) {
  to_dds(in.header, out.header());
  out.p_ref_W() = in.p_ref_W;
  out.q_W_Sref() = in.q_W_Sref;
  out.v_ref_S() = in.v_ref_S;
  out.w_ref_S() = in.w_ref_S;
  out.mode(mode_to_dds(in.mode));
  out.anchor_id(in.anchor_id);
  out.passivity_energy_J(in.passivity_energy_J);
}

void to_dds(const msgs::Feedback& in, teleop_msgs::Feedback& out) {
  to_dds(in.header, out.header());
  out.wrench_ext_S() = in.wrench_ext_S;
  out.in_contact(in.in_contact);
  out.echo_sequence(in.echo_sequence);
  out.echo_stamp_ns(in.echo_stamp_ns);
  out.echo_held_ns(in.echo_held_ns);
  out.passivity_energy_J(in.passivity_energy_J);
}

void to_dds(const msgs::VehicleState& in, teleop_msgs::VehicleState& out) {
  to_dds(in.header, out.header());
  out.p_W_S() = in.p_W_S;
  out.q_W_S() = in.q_W_S;
  out.v_W() = in.v_W;
  out.w_S() = in.w_S;
  out.wrench_ext_S() = in.wrench_ext_S;
  out.mode(mode_to_dds(in.mode));
  out.anchor_id(in.anchor_id);
  out.references_valid(in.references_valid);
  out.references_rejected(in.references_rejected);
  out.reference_timeouts(in.reference_timeouts);
  out.deadline_missed(in.deadline_missed);
  out.p_ref_W() = in.p_ref_W;
  out.q_W_Sref() = in.q_W_Sref;
}

void to_dds(const msgs::Ping& in, teleop_msgs::Ping& out) {
  to_dds(in.header, out.header());
  out.echo_sequence(in.echo_sequence);
  out.echo_stamp_ns(in.echo_stamp_ns);
}

void from_dds(const teleop_msgs::Reference& in, msgs::Reference& out) {
  from_dds(in.header(), out.header);
  out.p_ref_W = in.p_ref_W();
  out.q_W_Sref = in.q_W_Sref();
  out.v_ref_S = in.v_ref_S();
  out.w_ref_S = in.w_ref_S();
  out.mode = mode_from_dds(in.mode());
  out.anchor_id = in.anchor_id();
  out.passivity_energy_J = in.passivity_energy_J();
}

void from_dds(const teleop_msgs::Feedback& in, msgs::Feedback& out) {
  from_dds(in.header(), out.header);
  out.wrench_ext_S = in.wrench_ext_S();
  out.in_contact = in.in_contact();
  out.echo_sequence = in.echo_sequence();
  out.echo_stamp_ns = in.echo_stamp_ns();
  out.echo_held_ns = in.echo_held_ns();
  out.passivity_energy_J = in.passivity_energy_J();
}

void from_dds(const teleop_msgs::VehicleState& in, msgs::VehicleState& out) {
  from_dds(in.header(), out.header);
  out.p_W_S = in.p_W_S();
  out.q_W_S = in.q_W_S();
  out.v_W = in.v_W();
  out.w_S = in.w_S();
  out.wrench_ext_S = in.wrench_ext_S();
  out.mode = mode_from_dds(in.mode());
  out.anchor_id = in.anchor_id();
  out.references_valid = in.references_valid();
  out.references_rejected = in.references_rejected();
  out.reference_timeouts = in.reference_timeouts();
  out.deadline_missed = in.deadline_missed();
  out.p_ref_W = in.p_ref_W();
  out.q_W_Sref = in.q_W_Sref();
}

void from_dds(const teleop_msgs::Ping& in, msgs::Ping& out) {
  from_dds(in.header(), out.header);
  out.echo_sequence = in.echo_sequence();
  out.echo_stamp_ns = in.echo_stamp_ns();
}

}  // namespace teleop::transport::fastdds
