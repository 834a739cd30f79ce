#pragma once
// Turns recorded session logs (MCAP, written by teleop-station / teleop-vehicle) into the
// uniformly sampled series teleop::identify fits: the haptic side of eq. (2) from a station
// log, the vehicle side of eq. (3) from a vehicle log. Several logs may be joined; a log, a
// mode change or a loop stall starts a new run (a break: no fitted segment crosses it).
//
// Timing, as the simulated devices (and a real driver behind the same interface) produce it:
// the state read at tick k is the one integrated over the previous tick interval, so state
// samples live at t_{k-1}; the command computed at tick k acts over the next interval. The
// samples are re-timed accordingly; the haptic side is fitted on its ticks with each interval's
// real length (LoadOptions::tick_steps), the vehicle side resampled onto one uniform grid
// (linear interpolation between the ticks; its plant steps the nominal period).
//
// Errors (std::runtime_error) name the file and what is missing: a channel, enough samples,
// the right side. A torn tail is not an error: the valid part is used and a note says so.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "identify/identify.hpp"

namespace teleop::identify_tool {

using math::Vec6;

enum class SideChoice { kAuto, kHaptic, kVehicle, kBoth };

// One log read in a single pass: the channels of both sides, decoded. Which side(s) it holds
// follows from its channel counts. Throws "<file>: ..." if it is missing or not an MCAP file;
// a torn tail is not an error (torn, valid_end say where the valid data ends).
struct LogContents {
  std::string path;
  bool station = false;     // has every channel eq. (2) needs
  bool vehicle = false;     // has every channel eq. (3) needs
  bool torn = false;
  std::uint64_t valid_end = 0, file_size = 0;
  std::map<std::string, std::size_t> counts;  // messages per topic
  bool has(const std::vector<std::string>& channels) const;
  struct Streams;
  std::shared_ptr<const Streams> streams;
};
LogContents read_log(const std::string& path);

// Loop timing of one side of one log, for the report.
struct TimingInfo {
  std::size_t ticks = 0;
  double median_dt = 0.0, max_dt = 0.0;  // [s]
  std::size_t late_ticks = 0;            // intervals > 1.5 median
  std::size_t stalls = 0;                // intervals > stall_s: a break there
};

struct HapticSeries {
  identify::AdmittanceData data;  // V_H, tau_H, tau_fb in H, dt, breaks
  std::vector<double> t;          // sample times, seconds since the first log's start [s]
  std::vector<std::string> notes; // torn tails, dropped spans, timing
  TimingInfo timing;
};

struct VehicleSeries {
  identify::ImpedanceData data;   // e_pose, e_twist, tau_ext, kinematic offsets, dt, breaks
  std::vector<double> t;          // [s]
  std::vector<std::string> notes;
  TimingInfo timing;
  std::size_t track_samples = 0, hold_samples = 0;  // resampled samples kept / dropped
};

struct LoadOptions {
  double dt = 0.0;          // resampling period [s]; 0 = the median tick interval of the logs
  double stall_s = 0.05;    // a tick interval longer than this breaks the series
  double min_run_s = 3.0;   // runs shorter than this are dropped (too short for a segment)
  // Haptic side: keep the ticks as they are and give the fit each interval's real length
  // (AdmittanceData::h), instead of resampling onto the uniform grid: the loop's tick jitter
  // is then in the model, not an error of it. false = resample (the vehicle always is).
  bool tick_steps = true;
  bool kinematic_offsets = true;  // vehicle: fill ImpedanceData's pose/twist rate offsets
};

// Both throw std::runtime_error naming the file and the channel when a log lacks what the
// side needs, or when nothing usable is left (e.g. no track-mode span long enough).
HapticSeries load_haptic(const std::vector<const LogContents*>& logs, const LoadOptions& opt);
VehicleSeries load_vehicle(const std::vector<const LogContents*>& logs, const LoadOptions& opt);
// The same, reading the files first.
HapticSeries load_haptic(const std::vector<std::string>& paths, const LoadOptions& opt);
VehicleSeries load_vehicle(const std::vector<std::string>& paths, const LoadOptions& opt);

// The channels each side needs (for messages and side detection).
const std::vector<std::string>& haptic_channels();
const std::vector<std::string>& vehicle_channels();

}  // namespace teleop::identify_tool
