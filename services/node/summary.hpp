#pragma once
// Exit summaries: what a node did, as typed structs. The services print them (one line per
// part, the format operators and scripts have always read) and write them as YAML with
// `--summary FILE`; tests read that file back into the same struct (read_*_summary).
//
// Each struct's field list lives once, in its visit() function: the YAML writer and the
// strict reader both walk it.

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "devices/haptic_device.hpp"
#include "link/impairment_model.hpp"
#include "runtime/ports.hpp"
#include "stats/histogram.hpp"

namespace teleop::service {

// Quantiles of a histogram [us]: nearest-rank percentiles within stats::LogHistogram's
// relative error (0.2 %) of the exact ones, to 134 s; max exact.
struct Quantiles {
  std::uint64_t n = 0;
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
};
Quantiles quantiles_of(const stats::LogHistogram& h);

// The host's loop: cycles and timing (the lockstep host reports cycles only).
struct LoopSummary {
  std::uint64_t cycles = 0, overruns = 0, missed = 0;
  Quantiles period_jitter_us, wake_late_us, step_us;
};

struct Resources {
  double cpu_s = 0, wall_s = 0, peak_rss_mb = 0;
  double cpu_percent() const { return wall_s > 0 ? 100.0 * cpu_s / wall_s : 0.0; }
};

// DDS Security: remote participants this one discovered, and whether they authenticated in
// time (all 0 on an open domain, or on a backend that cannot tell: docs/security.md).
struct SecurityPeers {
  std::int64_t discovered = 0, authenticated = 0, failed = 0;
};

// Delay-scaled rate control (station/delay_scaling.hpp): the round-trip estimate and scale at
// exit, the smallest scale applied while armed, outlier round trips rejected.
struct DelayScalingSummary {
  bool enabled = false;
  double rtt_estimate_s = 0, scale = 1, min_scale_armed = 1;
  std::uint64_t rejected = 0;
};

// Arming on a two-way link (station/station_core.hpp): the status at exit (why the station
// holds, if it does: "waiting_for_echo" on a one-way link) and when, from the first cycle,
// the operator first asked to arm, the station armed (the vehicle echoed its references
// freshly) and the vehicle first tracked its anchor [s]; -1: never.
struct ArmingSummary {
  std::string status = "ok";
  double first_request_s = -1, first_arm_s = -1, first_track_s = -1;
  std::uint64_t cycles_waiting_for_echo = 0;
};

// This process's CPU time and peak RSS over `wall_s` of running.
Resources process_resources(double wall_s);

struct StationSummary {
  std::uint32_t vehicle_id = 0;
  LoopSummary loop;
  Quantiles rtt_us;  // in-band round trip (Feedback echo)
  runtime::InboxCounts feedback, state;
  std::uint64_t references_sent = 0, arms = 0;
  ArmingSummary arming;
  std::uint64_t device_faults = 0;  // cycles the device reading was not ok
  double max_contact_force_N = 0;
  // The tool tip from the CoM the vehicle reports in VehicleState (its world or model), in S
  // [m]; tool_known false: no VehicleState arrived, tool_r_ST_S is zero.
  bool tool_known = false;
  std::array<double, 3> tool_r_ST_S{};
  // Off-axis coupling ratio per intended axis (mean over segments; -1: no segment), mean.
  std::array<double, 6> coupling_ratio{{-1, -1, -1, -1, -1, -1}};
  double coupling_mean = -1;
  DelayScalingSummary delay_scaling;
  link::ImpairmentCounters link_reference;
  devices::DeviceReport device;
  SecurityPeers security;
  Resources resources;
  std::string recording;
};

struct VehicleSummary {
  std::uint32_t vehicle_id = 0;
  LoopSummary loop;
  runtime::InboxCounts reference;
  bool tracking = false;  // mode at exit
  std::uint32_t anchor = 0;
  std::uint64_t holds = 0, reference_timeouts = 0, platform_faults = 0;
  double max_contact_force_N = 0;
  double max_pitch_in_contact_deg = 0;  // largest |pitch| of S in W while in contact [deg]
  // Largest |attitude error| e_R (eq. 5, the vehicle against its reference) while in contact:
  // the part of the pitch the rotational impedance K_v sets [deg].
  double max_attitude_error_in_contact_deg = 0;
  double passivity_dissipated_J = 0, passivity_max_drift_m = 0, passivity_max_drift_rad = 0;
  bool passivity_on = false;
  std::uint64_t feedback_sent = 0, state_sent = 0;
  link::ImpairmentCounters link_feedback;
  devices::DeviceReport platform;
  SecurityPeers security;
  Resources resources;
  std::string recording;
};

// The human-readable lines ("station: references sent=... ") to `out`.
void print(std::FILE* out, const StationSummary& s);
void print(std::FILE* out, const VehicleSummary& s);
// YAML file; throws std::runtime_error naming the path when it cannot be written.
void write_yaml(const std::string& path, const StationSummary& s);
void write_yaml(const std::string& path, const VehicleSummary& s);
// Strict reading of what write_yaml wrote; throws config::ConfigError.
StationSummary read_station_summary(const std::string& path);
VehicleSummary read_vehicle_summary(const std::string& path);

}  // namespace teleop::service
