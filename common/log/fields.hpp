#pragma once
// One field list per recordable type, in IDL declaration order. The CDR encoder, the CDR
// decoder and the CSV export all walk these lists, so a type's wire layout, its decoding and
// its export columns cannot drift apart. The messages' lists are the ones msgs/messages.hpp
// declares (the same lists build their equality and the vendor converters); the signal and
// Foxglove types are listed here. LogType<T> names the MCAP schema of each type.
//
// A visitor V provides `v(name, field)` for primitives and std::array fields and
// `v.nested(name, struct)` for nested structs. S may be const (encoding) or not (decoding).

#include <string_view>
#include <type_traits>

#include "log/foxglove.hpp"
#include "log/signals.hpp"
#include "msgs/messages.hpp"

namespace teleop::log {

template <class S, class Plain>
using IfStruct = std::enable_if_t<std::is_same_v<std::remove_const_t<S>, Plain>, int>;

// The messages' lists are written once, in msgs/messages.hpp (msgs/field_list.hpp).
using msgs::visit_fields;

template <class S, class V, IfStruct<S, signals::Pose> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("p", s.p);
  v("q", s.q);
}

template <class S, class V, IfStruct<S, signals::Twist> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("twist", s.twist);
}

template <class S, class V, IfStruct<S, signals::PoseError> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("e_p", s.e_p);
  v("e_R", s.e_R);
}

template <class S, class V, IfStruct<S, signals::Wrench> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("wrench", s.wrench);
}

template <class S, class V, IfStruct<S, signals::ModeSignal> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("mode", s.mode);
  v("anchor_id", s.anchor_id);
}

template <class S, class V, IfStruct<S, signals::Counters> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("values", s.values);
}

template <class S, class V, IfStruct<S, signals::LinkCounters> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("offered", s.offered);
  v("delivered", s.delivered);
  v("dropped", s.dropped);
  v("duplicated", s.duplicated);
  v("reordered", s.reordered);
  v("delayed", s.delayed);
}

template <class S, class V, IfStruct<S, signals::PassivityPort> = 0>
void visit_fields(S& s, V& v) {
  v("power_W", s.power_W);
  v("observed_J", s.observed_J);
  v("damping", s.damping);
  v("dissipated_J", s.dissipated_J);
  v("energy_in_J", s.energy_in_J);
  v("energy_out_J", s.energy_out_J);
}

template <class S, class V, IfStruct<S, signals::StationPassivity> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v.nested("port", s.port);
}

template <class S, class V, IfStruct<S, signals::VehiclePassivity> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v.nested("port", s.port);
  v("drift_m", s.drift_m);
}

template <class S, class V, IfStruct<S, signals::StationCounters> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("feedback_accepted", s.feedback_accepted);
  v("feedback_rejected", s.feedback_rejected);
  v("state_accepted", s.state_accepted);
  v("state_rejected", s.state_rejected);
  v("feedback_deadline_missed", s.feedback_deadline_missed);
  v("intended_axis", s.intended_axis);
  v("armed", s.armed);
  v("status", s.status);
}

template <class S, class V, IfStruct<S, signals::RoundTrip> = 0>
void visit_fields(S& s, V& v) {
  v("stamp_ns", s.stamp_ns);
  v("rtt_s", s.rtt_s);
  v("held_s", s.held_s);
  v("rtt_estimate_s", s.rtt_estimate_s);
  v("delay_scale", s.delay_scale);
}

// Foxglove schemas (idl/foxglove.idl). Bounded strings and sequences are visited like any
// field; the CDR coder knows their layout.
namespace fg = foxglove;

template <class S, class V, IfStruct<S, fg::Time> = 0>
void visit_fields(S& s, V& v) {
  v("sec", s.sec);
  v("nsec", s.nsec);
}

template <class S, class V, IfStruct<S, fg::Duration> = 0>
void visit_fields(S& s, V& v) {
  v("sec", s.sec);
  v("nsec", s.nsec);
}

template <class S, class V, IfStruct<S, fg::Vector3> = 0>
void visit_fields(S& s, V& v) {
  v("x", s.x);
  v("y", s.y);
  v("z", s.z);
}

template <class S, class V, IfStruct<S, fg::Quaternion> = 0>
void visit_fields(S& s, V& v) {
  v("x", s.x);
  v("y", s.y);
  v("z", s.z);
  v("w", s.w);
}

template <class S, class V, IfStruct<S, fg::Pose> = 0>
void visit_fields(S& s, V& v) {
  v.nested("position", s.position);
  v.nested("orientation", s.orientation);
}

template <class S, class V, IfStruct<S, fg::Color> = 0>
void visit_fields(S& s, V& v) {
  v("r", s.r);
  v("g", s.g);
  v("b", s.b);
  v("a", s.a);
}

template <class S, class V, IfStruct<S, fg::FrameTransform> = 0>
void visit_fields(S& s, V& v) {
  v.nested("timestamp", s.timestamp);
  v("parent_frame_id", s.parent_frame_id);
  v("child_frame_id", s.child_frame_id);
  v.nested("translation", s.translation);
  v.nested("rotation", s.rotation);
}

template <class S, class V, IfStruct<S, fg::FrameTransforms> = 0>
void visit_fields(S& s, V& v) {
  v("transforms", s.transforms);
}

template <class S, class V, IfStruct<S, fg::PoseInFrame> = 0>
void visit_fields(S& s, V& v) {
  v.nested("timestamp", s.timestamp);
  v("frame_id", s.frame_id);
  v.nested("pose", s.pose);
}

template <class S, class V, IfStruct<S, fg::ArrowPrimitive> = 0>
void visit_fields(S& s, V& v) {
  v.nested("pose", s.pose);
  v("shaft_length", s.shaft_length);
  v("shaft_diameter", s.shaft_diameter);
  v("head_length", s.head_length);
  v("head_diameter", s.head_diameter);
  v.nested("color", s.color);
}

template <class S, class V, IfStruct<S, fg::CubePrimitive> = 0>
void visit_fields(S& s, V& v) {
  v.nested("pose", s.pose);
  v.nested("size", s.size);
  v.nested("color", s.color);
}

template <class S, class V, IfStruct<S, fg::SpherePrimitive> = 0>
void visit_fields(S& s, V& v) {
  v.nested("pose", s.pose);
  v.nested("size", s.size);
  v.nested("color", s.color);
}

template <class S, class V, IfStruct<S, fg::CylinderPrimitive> = 0>
void visit_fields(S& s, V& v) {
  v.nested("pose", s.pose);
  v.nested("size", s.size);
  v("bottom_scale", s.bottom_scale);
  v("top_scale", s.top_scale);
  v.nested("color", s.color);
}

template <class S, class V, IfStruct<S, fg::SceneEntity> = 0>
void visit_fields(S& s, V& v) {
  v.nested("timestamp", s.timestamp);
  v("frame_id", s.frame_id);
  v("id", s.id);
  v.nested("lifetime", s.lifetime);
  v("frame_locked", s.frame_locked);
  v("metadata", s.metadata);
  v("arrows", s.arrows);
  v("cubes", s.cubes);
  v("spheres", s.spheres);
  v("cylinders", s.cylinders);
  v("lines", s.lines);
  v("triangles", s.triangles);
  v("texts", s.texts);
  v("models", s.models);
}

template <class S, class V, IfStruct<S, fg::SceneUpdate> = 0>
void visit_fields(S& s, V& v) {
  v("deletions", s.deletions);
  v("entities", s.entities);
}

// Which IDL file holds a type's definition (both are embedded in the library).
enum class IdlSource { kMessages, kSignals, kFoxglove };

// The IDL texts, embedded at build time (the binary does not need the source tree).
std::string_view idl_text(IdlSource source);

template <class T>
struct LogType;

#define TELEOP_LOG_TYPE(Type, name, source)                 \
  template <>                                               \
  struct LogType<Type> {                                    \
    static constexpr std::string_view kSchemaName = name;   \
    static constexpr IdlSource kIdl = source;               \
  }

TELEOP_LOG_TYPE(msgs::Reference, msgs::MessageTraits<msgs::Reference>::kTypeName,
                IdlSource::kMessages);
TELEOP_LOG_TYPE(msgs::Feedback, msgs::MessageTraits<msgs::Feedback>::kTypeName,
                IdlSource::kMessages);
TELEOP_LOG_TYPE(msgs::VehicleState, msgs::MessageTraits<msgs::VehicleState>::kTypeName,
                IdlSource::kMessages);
TELEOP_LOG_TYPE(msgs::Ping, msgs::MessageTraits<msgs::Ping>::kTypeName, IdlSource::kMessages);
TELEOP_LOG_TYPE(signals::Pose, "teleop_signals::Pose", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::Twist, "teleop_signals::Twist", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::PoseError, "teleop_signals::PoseError", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::Wrench, "teleop_signals::Wrench", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::ModeSignal, "teleop_signals::ModeSignal", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::Counters, "teleop_signals::Counters", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::LinkCounters, "teleop_signals::LinkCounters", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::StationPassivity, "teleop_signals::StationPassivity", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::VehiclePassivity, "teleop_signals::VehiclePassivity", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::StationCounters, "teleop_signals::StationCounters", IdlSource::kSignals);
TELEOP_LOG_TYPE(signals::RoundTrip, "teleop_signals::RoundTrip", IdlSource::kSignals);
TELEOP_LOG_TYPE(foxglove::FrameTransforms, "foxglove::FrameTransforms", IdlSource::kFoxglove);
TELEOP_LOG_TYPE(foxglove::SceneUpdate, "foxglove::SceneUpdate", IdlSource::kFoxglove);
TELEOP_LOG_TYPE(foxglove::PoseInFrame, "foxglove::PoseInFrame", IdlSource::kFoxglove);

#undef TELEOP_LOG_TYPE

// Fields appended to a recorded type after logs of it were written, named by the first of
// them (they are the last in its list): a record that ends right before that field is one of
// the older layout, and decodes with the appended fields at their defaults, so the readers
// (log::Reader, teleop-log) keep reading older logs (each file's own schema text, which
// Foxglove reads, describes the layout it holds). nullptr: the type has only ever had one layout.
template <class T>
struct AppendedFields {
  static constexpr const char* kFirst = nullptr;
};
template <>
struct AppendedFields<msgs::VehicleState> {
  static constexpr const char* kFirst = "r_ST_S";  // the tool tip, added in 2026-12
};

// The fixed-size types (every field a number or a fixed array): the CSV export and the
// fuzzers walk these. The Foxglove types above are recordable but not CSV-exported.
// Calls f(T{}) style: f.template operator()<T>() is awkward in C++17, so f receives a
// default-constructed sample of each recordable type, for dispatch by schema name.
template <class F>
void for_each_log_type(F&& f) {
  f(msgs::Reference{});
  f(msgs::Feedback{});
  f(msgs::VehicleState{});
  f(msgs::Ping{});
  f(signals::Pose{});
  f(signals::Twist{});
  f(signals::PoseError{});
  f(signals::Wrench{});
  f(signals::ModeSignal{});
  f(signals::Counters{});
  f(signals::LinkCounters{});
  f(signals::StationPassivity{});
  f(signals::VehiclePassivity{});
  f(signals::StationCounters{});
  f(signals::RoundTrip{});
}

}  // namespace teleop::log
