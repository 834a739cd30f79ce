#pragma once
// Plain C++ mirrors of idl/teleop_msgs.idl: what the application, the cores, the recorder
// and the tests use. No vendor type ever leaves common/transport/<vendor>/; backends convert
// between these and their generated types. Field meaning, unit and frame are documented
// once, in the IDL; names here are identical. Each message's fields are listed once, below
// (msgs/field_list.hpp says what is built from the lists).

#include <cstdint>
#include <string_view>

#include "msgs/field_list.hpp"

namespace teleop::msgs {

enum class Mode : std::uint8_t { kHold = 0, kTrack = 1 };

// The field lists, in IDL order (the CDR layout follows it). X(type, name, default); unit and
// frame beside each, meaning in the IDL.
#define TELEOP_MSGS_SAMPLE_HEADER_FIELDS(X) \
  X(std::uint32_t, vehicle_id, 0)           \
  X(std::uint64_t, sequence_number, 0)      \
  X(std::int64_t, stamp_ns, 0) /* sender steady clock [ns] */

#define TELEOP_MSGS_REFERENCE_FIELDS(X)                      \
  X(SampleHeader, header, {})                                \
  X(Double3, p_WSref, {})             /* [m] in W */         \
  X(Double4, q_WSref, kIdentityWxyz)  /* [w,x,y,z], Sref -> W */ \
  X(Double3, v_ref_Sref, {})          /* [m/s] in Sref */    \
  X(Double3, w_ref_Sref, {})          /* [rad/s] in Sref */  \
  X(Mode, mode, Mode::kHold)                                 \
  X(std::uint32_t, anchor_id, 0)                             \
  X(double, passivity_energy_J, 0.0) /* [J] */

#define TELEOP_MSGS_FEEDBACK_FIELDS(X)                       \
  X(SampleHeader, header, {})                                \
  X(Double6, wrench_ext_S, {}) /* [N; N m] at CoM in S */    \
  X(bool, in_contact, false)                                 \
  X(std::uint64_t, echo_sequence, 0)                         \
  X(std::int64_t, echo_stamp_ns, 0) /* station clock [ns] */ \
  X(std::int64_t, echo_held_ns, 0)  /* [ns] */               \
  X(double, passivity_energy_J, 0.0) /* [J] */

#define TELEOP_MSGS_VEHICLE_STATE_FIELDS(X)                        \
  X(SampleHeader, header, {})                                      \
  X(Double3, p_WS, {})               /* [m] in W */                \
  X(Double4, q_WS, kIdentityWxyz)    /* [w,x,y,z], S -> W */       \
  X(Double3, v_W, {})                /* [m/s] in W */              \
  X(Double3, w_S, {})                /* [rad/s] in S */            \
  X(Double6, wrench_ext_S, {})       /* [N; N m] at CoM in S */    \
  X(Mode, mode, Mode::kHold)                                       \
  X(std::uint32_t, anchor_id, 0)                                   \
  X(std::uint64_t, references_valid, 0)                            \
  X(std::uint64_t, references_rejected, 0)                         \
  X(std::uint64_t, reference_timeouts, 0)                          \
  X(std::uint64_t, deadline_missed, 0)                             \
  X(Double3, p_WSref, {})              /* [m] in W */              \
  X(Double4, q_WSref, kIdentityWxyz)   /* [w,x,y,z], Sref -> W */  \
  X(Double3, r_ST_S, {})               /* tool tip from the CoM, in S [m] (appended: log/fields.hpp AppendedFields) */

#define TELEOP_MSGS_PING_FIELDS(X)    \
  X(SampleHeader, header, {})         \
  X(std::uint64_t, echo_sequence, 0)  \
  X(std::int64_t, echo_stamp_ns, 0)

TELEOP_FIELD_STRUCT(SampleHeader, TELEOP_MSGS_SAMPLE_HEADER_FIELDS);
TELEOP_FIELD_STRUCT(Reference, TELEOP_MSGS_REFERENCE_FIELDS);
TELEOP_FIELD_STRUCT(Feedback, TELEOP_MSGS_FEEDBACK_FIELDS);
TELEOP_FIELD_STRUCT(VehicleState, TELEOP_MSGS_VEHICLE_STATE_FIELDS);
TELEOP_FIELD_STRUCT(Ping, TELEOP_MSGS_PING_FIELDS);

// Compile-time facts about each message: its DDS type name (identical on both vendors,
// which is what lets a mixed pair match) and a short name used in topic names and logs.
template <class T>
struct MessageTraits;

template <>
struct MessageTraits<Reference> {
  static constexpr std::string_view kTypeName = "teleop_msgs::Reference";
  static constexpr std::string_view kShortName = "reference";
};
template <>
struct MessageTraits<Feedback> {
  static constexpr std::string_view kTypeName = "teleop_msgs::Feedback";
  static constexpr std::string_view kShortName = "feedback";
};
template <>
struct MessageTraits<VehicleState> {
  static constexpr std::string_view kTypeName = "teleop_msgs::VehicleState";
  static constexpr std::string_view kShortName = "vehicle_state";
};
template <>
struct MessageTraits<Ping> {
  static constexpr std::string_view kTypeName = "teleop_msgs::Ping";
  static constexpr std::string_view kShortName = "ping";
};

}  // namespace teleop::msgs
