#pragma once
// Field-by-field conversion between the plain message structs (msgs/messages.hpp) and the
// C structs idlc generates from idl/teleop_msgs.idl. Private to this folder (it includes
// the generated Cyclone header); allocation-free, because every message is fixed-size.

#include <algorithm>
#include <cstddef>

#include "msgs/messages.hpp"
#include "cyclonedds/teleop_msgs.h"

namespace teleop::transport::cyclonedds {

template <class Array, std::size_t N>
void copy_to(const Array& from, double (&to)[N]) {
  static_assert(std::tuple_size<Array>::value == N, "IDL and plain array lengths differ");
  std::copy(from.begin(), from.end(), to);
}
template <class Array, std::size_t N>
void copy_from(const double (&from)[N], Array& to) {
  static_assert(std::tuple_size<Array>::value == N, "IDL and plain array lengths differ");
  std::copy(from, from + N, to.begin());
}

inline void to_dds(const msgs::SampleHeader& in, teleop_msgs_SampleHeader& out) {
  out.vehicle_id = in.vehicle_id;
  out.sequence_number = in.sequence_number;
  out.stamp_ns = in.stamp_ns;
}
inline void from_dds(const teleop_msgs_SampleHeader& in, msgs::SampleHeader& out) {
  out.vehicle_id = in.vehicle_id;
  out.sequence_number = in.sequence_number;
  out.stamp_ns = in.stamp_ns;
}

inline void to_dds(const msgs::Reference& in, teleop_msgs_Reference& out) {
  to_dds(in.header, out.header);
  copy_to(in.p_ref_W, out.p_ref_W);
  copy_to(in.q_W_Sref, out.q_W_Sref);
  copy_to(in.v_ref_S, out.v_ref_S);
  copy_to(in.w_ref_S, out.w_ref_S);
  out.mode = static_cast<uint8_t>(in.mode);
  out.anchor_id = in.anchor_id;
  out.passivity_energy_J = in.passivity_energy_J;
}
// The wire mode byte is copied as is (an unknown value stays unknown): validating it is the
// receiver's job, which counts and logs rejects.
inline void from_dds(const teleop_msgs_Reference& in, msgs::Reference& out) {
  from_dds(in.header, out.header);
  copy_from(in.p_ref_W, out.p_ref_W);
  copy_from(in.q_W_Sref, out.q_W_Sref);
  copy_from(in.v_ref_S, out.v_ref_S);
  copy_from(in.w_ref_S, out.w_ref_S);
  out.mode = static_cast<msgs::Mode>(in.mode);
  out.anchor_id = in.anchor_id;
  out.passivity_energy_J = in.passivity_energy_J;
}

inline void to_dds(const msgs::Feedback& in, teleop_msgs_Feedback& out) {
  to_dds(in.header, out.header);
  copy_to(in.wrench_ext_S, out.wrench_ext_S);
  out.in_contact = in.in_contact;
  out.echo_sequence = in.echo_sequence;
  out.echo_stamp_ns = in.echo_stamp_ns;
  out.echo_held_ns = in.echo_held_ns;
  out.passivity_energy_J = in.passivity_energy_J;
}
inline void from_dds(const teleop_msgs_Feedback& in, msgs::Feedback& out) {
  from_dds(in.header, out.header);
  copy_from(in.wrench_ext_S, out.wrench_ext_S);
  out.in_contact = in.in_contact;
  out.echo_sequence = in.echo_sequence;
  out.echo_stamp_ns = in.echo_stamp_ns;
  out.echo_held_ns = in.echo_held_ns;
  out.passivity_energy_J = in.passivity_energy_J;
}

inline void to_dds(const msgs::VehicleState& in, teleop_msgs_VehicleState& out) {
  to_dds(in.header, out.header);
  copy_to(in.p_W_S, out.p_W_S);
  copy_to(in.q_W_S, out.q_W_S);
  copy_to(in.v_W, out.v_W);
  copy_to(in.w_S, out.w_S);
  copy_to(in.wrench_ext_S, out.wrench_ext_S);
  out.mode = static_cast<uint8_t>(in.mode);
  out.anchor_id = in.anchor_id;
  out.references_valid = in.references_valid;
  out.references_rejected = in.references_rejected;
  out.reference_timeouts = in.reference_timeouts;
  out.deadline_missed = in.deadline_missed;
  copy_to(in.p_ref_W, out.p_ref_W);
  copy_to(in.q_W_Sref, out.q_W_Sref);
}
inline void from_dds(const teleop_msgs_VehicleState& in, msgs::VehicleState& out) {
  from_dds(in.header, out.header);
  copy_from(in.p_W_S, out.p_W_S);
  copy_from(in.q_W_S, out.q_W_S);
  copy_from(in.v_W, out.v_W);
  copy_from(in.w_S, out.w_S);
  copy_from(in.wrench_ext_S, out.wrench_ext_S);
  out.mode = static_cast<msgs::Mode>(in.mode);
  out.anchor_id = in.anchor_id;
  out.references_valid = in.references_valid;
  out.references_rejected = in.references_rejected;
  out.reference_timeouts = in.reference_timeouts;
  out.deadline_missed = in.deadline_missed;
  copy_from(in.p_ref_W, out.p_ref_W);
  copy_from(in.q_W_Sref, out.q_W_Sref);
}

inline void to_dds(const msgs::Ping& in, teleop_msgs_Ping& out) {
  to_dds(in.header, out.header);
  out.echo_sequence = in.echo_sequence;
  out.echo_stamp_ns = in.echo_stamp_ns;
}
inline void from_dds(const teleop_msgs_Ping& in, msgs::Ping& out) {
  from_dds(in.header, out.header);
  out.echo_sequence = in.echo_sequence;
  out.echo_stamp_ns = in.echo_stamp_ns;
}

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
