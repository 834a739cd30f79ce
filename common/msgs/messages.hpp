#pragma once
// Plain C++ mirrors of idl/teleop_msgs.idl: what the application, the cores, the recorder
// and the tests use. No vendor type ever leaves common/transport/<vendor>/; backends convert
// between these and their generated types. Field meaning, unit and frame are documented
// once, in the IDL; names here are identical.

#include <array>
#include <cstdint>
#include <string_view>

namespace teleop::msgs {

enum class Mode : std::uint8_t { kHold = 0, kTrack = 1 };

struct SampleHeader {
  std::uint32_t vehicle_id = 0;
  std::uint64_t sequence_number = 0;
  std::int64_t stamp_ns = 0;  // sender steady clock [ns]
};

struct Reference {
  SampleHeader header;
  std::array<double, 3> p_ref_W{};           // [m] in W
  std::array<double, 4> q_W_Sref{1, 0, 0, 0};  // [w,x,y,z], Sref -> W
  std::array<double, 3> v_ref_S{};           // [m/s] in Sref
  std::array<double, 3> w_ref_S{};           // [rad/s] in Sref
  Mode mode = Mode::kHold;
  std::uint32_t anchor_id = 0;
  double passivity_energy_J = 0.0;  // [J]
};

struct Feedback {
  SampleHeader header;
  std::array<double, 6> wrench_ext_S{};  // [N; N m] at CoM in S
  bool in_contact = false;
  std::uint64_t echo_sequence = 0;
  std::int64_t echo_stamp_ns = 0;  // station clock [ns]
  std::int64_t echo_held_ns = 0;   // [ns]
  double passivity_energy_J = 0.0;  // [J]
};

struct VehicleState {
  SampleHeader header;
  std::array<double, 3> p_W_S{};           // [m] in W
  std::array<double, 4> q_W_S{1, 0, 0, 0};   // [w,x,y,z], S -> W
  std::array<double, 3> v_W{};             // [m/s] in W
  std::array<double, 3> w_S{};             // [rad/s] in S
  std::array<double, 6> wrench_ext_S{};    // [N; N m] at CoM in S
  Mode mode = Mode::kHold;
  std::uint32_t anchor_id = 0;
  std::uint64_t references_valid = 0;
  std::uint64_t references_rejected = 0;
  std::uint64_t reference_timeouts = 0;
  std::uint64_t deadline_missed = 0;
  std::array<double, 3> p_ref_W{};           // [m] in W
  std::array<double, 4> q_W_Sref{1, 0, 0, 0};  // [w,x,y,z], Sref -> W
};

struct Ping {
  SampleHeader header;
  std::uint64_t echo_sequence = 0;
  std::int64_t echo_stamp_ns = 0;
};

// Field-by-field equality (C++17 has no defaulted comparison).
inline bool operator==(const SampleHeader& a, const SampleHeader& b) {
  return a.vehicle_id == b.vehicle_id && a.sequence_number == b.sequence_number &&
         a.stamp_ns == b.stamp_ns;
}
inline bool operator==(const Reference& a, const Reference& b) {
  return a.header == b.header && a.p_ref_W == b.p_ref_W && a.q_W_Sref == b.q_W_Sref &&
         a.v_ref_S == b.v_ref_S && a.w_ref_S == b.w_ref_S && a.mode == b.mode &&
         a.anchor_id == b.anchor_id && a.passivity_energy_J == b.passivity_energy_J;
}
inline bool operator==(const Feedback& a, const Feedback& b) {
  return a.header == b.header && a.wrench_ext_S == b.wrench_ext_S &&
         a.in_contact == b.in_contact && a.echo_sequence == b.echo_sequence &&
         a.echo_stamp_ns == b.echo_stamp_ns && a.echo_held_ns == b.echo_held_ns &&
         a.passivity_energy_J == b.passivity_energy_J;
}
inline bool operator==(const VehicleState& a, const VehicleState& b) {
  return a.header == b.header && a.p_W_S == b.p_W_S && a.q_W_S == b.q_W_S && a.v_W == b.v_W &&
         a.w_S == b.w_S && a.wrench_ext_S == b.wrench_ext_S && a.mode == b.mode &&
         a.anchor_id == b.anchor_id && a.references_valid == b.references_valid &&
         a.references_rejected == b.references_rejected &&
         a.reference_timeouts == b.reference_timeouts && a.deadline_missed == b.deadline_missed &&
         a.p_ref_W == b.p_ref_W && a.q_W_Sref == b.q_W_Sref;
}
inline bool operator==(const Ping& a, const Ping& b) {
  return a.header == b.header && a.echo_sequence == b.echo_sequence &&
         a.echo_stamp_ns == b.echo_stamp_ns;
}
template <class T>
bool operator!=(const T& a, const T& b) {
  return !(a == b);
}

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
