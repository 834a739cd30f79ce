#pragma once
// Plain C++ mirrors of idl/teleop_signals.idl: internal signals the services record next to
// the DDS messages (handle pose, human wrench, rendered feedback, vehicle pose/twist, contact
// wrench, tracking errors, mode, counters, link impairment counters). Field meaning, unit and
// frame are documented once, in the IDL; names here are identical. Frames of the generic Pose,
// Twist, PoseError and Wrench are carried by the channel (topic and metadata), not by the type.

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

// A pose error [e_p; e_R] (control/models.hpp, eq. 4-5), not a twist.
struct PoseError {
  std::int64_t stamp_ns = 0;
  std::array<double, 3> e_p{};  // [m]
  std::array<double, 3> e_R{};  // [rad]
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

// Time-domain passivity at one link port (passivity/tdpa.hpp).
struct PassivityPort {
  double power_W = 0.0;       // power into the link this step [W]
  double observed_J = 0.0;    // observed energy W = remote in - local out [J]
  double damping = 0.0;       // station: alpha [N s/m]; vehicle: beta [m/(N s)]
  double dissipated_J = 0.0;  // by the passivity controller, cumulative [J]
  double energy_in_J = 0.0;   // into the link, cumulative [J]
  double energy_out_J = 0.0;  // out of the link, cumulative [J]
};

struct StationPassivity {
  std::int64_t stamp_ns = 0;
  PassivityPort port;
};

struct VehiclePassivity {
  std::int64_t stamp_ns = 0;
  PassivityPort port;
  double drift_m = 0.0;  // |linear reference drift| caused by the controller [m]
};

struct StationCounters {
  std::int64_t stamp_ns = 0;
  std::uint64_t feedback_accepted = 0;
  std::uint64_t feedback_rejected = 0;
  std::uint64_t state_accepted = 0;
  std::uint64_t state_rejected = 0;
  std::uint64_t feedback_deadline_missed = 0;
  std::uint64_t intended_axis = 0;  // the operator's intended axis + 2: 0 not known, 1 none, 2..7 x..yaw
  std::uint64_t armed = 0;          // 0 | 1
  std::uint64_t status = 0;         // station::StationStatus
};

// In-band round trip of the control loop, measured by the station from the Feedback echo.
struct RoundTrip {
  std::int64_t stamp_ns = 0;
  double rtt_s = 0.0;   // Reference sent -> its echo back, minus the vehicle's hold time [s]
  double held_s = 0.0;  // how long the vehicle held the echoed Reference before echoing it [s]
  double rtt_estimate_s = 0.0;  // delay scaling's round-trip estimate (station/delay_scaling.hpp) [s]
  double delay_scale = 1.0;     // the scale applied to the rate command this cycle [-]
};

}  // namespace teleop::log::signals
