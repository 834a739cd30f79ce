#pragma once
// N station/vehicle pairs (vehicle ids 1..N) on one DDS domain, real processes over real
// DDS, optionally across two network namespaces joined by a veth (the station of every pair
// in one, the vehicles in the other, as deploy/netns/two_hosts.sh), optionally with a CPU
// hog at a higher priority than the services. Reports per pair what the services' exit
// summaries say plus each process's CPU over a steady window, per thread.
//
// CPU = on-CPU time of every thread of the process (/proc/PID/task/TID/schedstat, ns) over
// the window / the window's wall time: % of one core. Threads are grouped by name
// (runtime::name_this_thread: rt-loop, dds-publish, dds-vendor, node-aux; Cyclone names
// its own: recvUC, tev, dq.builtins, gc, ...; the main thread has the process's name).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "harness.hpp"
#include "summary.hpp"

namespace teleop::scale {

struct PairsOptions {
  int pairs = 4;
  std::string station_vendor = "cyclonedds", vehicle_vendor = "cyclonedds";
  std::uint32_t domain = 227;
  std::string scenario;  // "" = tests/integration/scenarios/push_short.yaml (21 s)
  bool record = true;
  std::vector<std::string> station_overlays, vehicle_overlays;  // extra --config layers
  bool netns = false;         // stations and vehicles in two namespaces (needs root)
  double window_from_s = 4;   // CPU window: from this long after the last launch ...
  double window_s = 10;       // ... for this long
  double hog_at_s = -1;       // > 0: a SCHED_FIFO hog on every CPU from then ...
  double hog_s = 2;           // ... for this long (after the last launch)
  std::string dir;            // where logs and summaries go (required)
  bool floor = false;         // also run an empty 1 kHz loop here over the window (PairsRun::floor_pct)
};

struct ProcessCost {
  double percent = 0;                       // of one core over the window
  std::map<std::string, double> by_thread;  // name -> % of one core
};

struct PairResult {
  std::uint32_t id = 0;
  int station_rc = -1, vehicle_rc = -1;
  service::StationSummary station;
  service::VehicleSummary vehicle;
  ProcessCost station_cost, vehicle_cost;
  double armed_after_s = -1;  // first station/mode track after the first launch (-1: never / not recorded)
  std::string station_log, vehicle_log, station_out, vehicle_out;  // paths
  bool contact() const;            // both ends saw >= 3 N (half the scenarios' 6 N push)
  std::uint64_t rejects() const;   // every verdict but accepted and late, all three streams
  std::uint64_t late() const;      // late verdicts (safety::LateFilter: a stall's backlog), all three streams
  std::uint64_t cross_talk() const;  // wrong_vehicle verdicts, all three streams
  std::uint64_t writer_sessions() const;  // the three streams' sum (3 if undisturbed)
};

struct PairsRun {
  std::vector<PairResult> pairs;
  double all_armed_after_s = -1;  // the last pair's armed_after_s (-1 if one never armed)
  double hog_cpu_s = 0;           // CPU the hog got (both cores)
  // An empty 1 kHz RealtimeLoop in the benchmark's process over the same window: what the
  // wake-ups alone cost in these minutes (on this VM that varies by 2x), % of one core; -1: off.
  double floor_pct = -1;
  std::int64_t hog_from_ns = 0, hog_to_ns = 0;  // CLOCK_MONOTONIC, the services' log clock
};

// Throws std::runtime_error when the namespaces cannot be made (not root).
PairsRun run_pairs(const PairsOptions& o);

// One line per pair and a total line: contact, rejects, sessions, RTT p50/p99, overruns, CPU.
std::string pair_table(const PairsRun& run);
// Per thread name: mean % of one core over the stations and over the vehicles.
std::string thread_table(const PairsRun& run);

// What a pair's vehicle did around the hog (PairsOptions::hog_at_s), from its recording, over
// [hog start - 1 s, hog end + 3 s]. docs/cost.md "Overload".
struct OverloadReport {
  integration::TrackReport track;   // holds by cause, largest reference gap
  bool in_order = true;             // accepted references' sequence numbers rise
  double max_age_ms = 0;            // receive - stamp of an accepted reference (one host, one clock)
  double max_excess_delay_ms = 0;   // that minus the fastest of the 7 s before it (safety::LateFilter)
  double max_reference_speed_mps = 0;  // per axis, between consecutive track references of one anchor
  double tracking_after_ms = -1;    // the first vehicle/mode track after the hog's end (-1: never)
};
OverloadReport overload_report(const PairResult& pair, const PairsRun& run);
// One line per pair of the report.
std::string overload_table(const PairsRun& run);

}  // namespace teleop::scale
