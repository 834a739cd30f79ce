#pragma once
// One stability point over real DDS: teleop-station and teleop-vehicle as two processes on
// the deployed configs plus the point's overrides (the layers the lockstep suite uses, passed
// as --config overlays), the delay and loss made by the services' own impairment layer; the
// suite's trace rebuilt from what the two services recorded. Shared by stability_dds_test
// (three points in CI) and stability_dds_sweep (the grid, a separate command).
//
// Differences from lockstep, by construction: the force judged is the vehicle's F/T reading
// (recorded), not the simulator's truth (not recorded). Both loops run at 1 kHz in real time.

#include <cstdint>
#include <string>

#include "stability_suite.hpp"

namespace teleop::stability {

struct DdsPair {
  std::string station_vendor = "cyclonedds", vehicle_vendor = "cyclonedds";
  std::uint32_t domain = 200;  // one per concurrent run
};

struct DdsPointRun {
  int station_rc = -1, vehicle_rc = -1;
  std::string station_output, vehicle_output;  // what each printed (summary lines)
  std::uint64_t arms = 0;                      // station arms (summary); > 1: re-armed after a hold
  Trace trace;                                 // empty if the station never armed
  PointResult result;                          // evaluate(point, trace)
  // A loop descheduled for > 100 ms (a loaded 2-core machine) makes the vehicle hold on its
  // reference watchdog and the station re-arm: correct, but the re-arm restarts the force
  // transient, so such a run says nothing about the delay's effect on stability.
  bool disturbed() const { return arms > 1; }
};

// Runs `p` over DDS with its files in `dir` (station/vehicle .mcap, .out, _<layer>.yaml,
// _summary.yaml); once more (in dir/again) if the first run was disturbed.
DdsPointRun run_point_over_dds(const Point& p, const DdsPair& pair, const std::string& dir);

// The suite's trace from the two recordings, in scenario time (0 = the station's first arming),
// up to `duration_s`.
Trace trace_of(const std::string& station_log, const std::string& vehicle_log, double duration_s);

}  // namespace teleop::stability
