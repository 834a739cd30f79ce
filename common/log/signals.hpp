#pragma once
// Plain C++ mirrors of idl/teleop_signals.idl: internal signals the services record next to
// the DDS messages (handle pose, human wrench, rendered feedback, vehicle pose/twist, contact
// wrench, mode, counters, link impairment counters). Field meaning, unit and frame are
// documented once, in the IDL; names here are identical. Frames of the generic Pose, Twist
// and Wrench are carried by the channel (topic and metadata), not by the type.

#include <array>
#include <cstdint>

namespace teleop::log::signals {

struct Pose {
  std::int64_t stamp_ns = 0;
  std::array<double, 3> p{};            // [m], child origin in parent
  std::array<double, 4> q{1, 0, 0, 0};  // [w,x,y,z], child -> parent
};

struct Twist {
  std::int64_t stamp_ns = 0;
  std::array<double, 6> twist{};  // [m/s; rad/s]
};

struct Wrench {
  std::int64_t stamp_ns = 0;
  std::array<double, 6> wrench{};  // [N; N m]
};

struct ModeSignal {
  std::int64_t stamp_ns = 0;
  std::uint8_t mode = 0;  // 0 = hold, 1 = track
  std::uint32_t anchor_id = 0;
};

struct Counters {
  std::int64_t stamp_ns = 0;
  std::array<std::uint64_t, 8> values{};  // names in channel metadata "names"
};

struct LinkCounters {
  std::int64_t stamp_ns = 0;
  std::uint64_t offered = 0;
  std::uint64_t delivered = 0;
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t delayed = 0;
};

struct PassivityPort {
  double power_W = 0.0;
  double observed_J = 0.0;
  double damping = 0.0;
  double dissipated_J = 0.0;
  double energy_in_J = 0.0;
};

struct StationPassivity {
  std::int64_t stamp_ns = 0;
  PassivityPort port;
  double energy_out_J = 0.0;
};

struct VehiclePassivity {
  std::int64_t stamp_ns = 0;
  PassivityPort port;
  double drift_m = 0.0;
};

struct StationCounters {
  std::int64_t stamp_ns = 0;
  std::uint64_t feedback_accepted = 0;
  std::uint64_t feedback_rejected = 0;
  std::uint64_t state_accepted = 0;
  std::uint64_t state_rejected = 0;
  std::uint64_t feedback_deadline_missed = 0;
  std::uint64_t intended_axis = 0;
  std::uint64_t armed = 0;
  std::uint64_t status = 0;
};

struct RoundTrip {
  std::int64_t stamp_ns = 0;
  double rtt_s = 0.0;
  double held_s = 0.0;
};

}  // namespace teleop::log::signals
