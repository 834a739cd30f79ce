#pragma once
// Stability suite: one push-and-slide run in lockstep per (round-trip delay, link condition,
// passivity mode), reduced to the figures that decide whether the contact is stable:
// contact-force overshoot, settling time, sustained oscillation after settling (hysteresis
// zero crossings of the force about its late mean), the energy the passivity observer sees
// at the two link ports, and the drift the passivity controller causes. Shared by the sweep
// program, its benchmark and the gtests.

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "lockstep_host.hpp"
#include "sim/scenario.hpp"

namespace teleop::stability {

// What the link does besides the delay. The delay is split evenly between the directions.
struct LinkCondition {
  std::string name;        // "clean", "jitter", "loss10"
  double jitter_a_s = 0.0;  // uniform jitter half-width per direction [s] (0 = none)
  double loss_p = 0.0;     // Bernoulli loss per sample, every stream [-]
};
LinkCondition clean();
LinkCondition jittery();  // +-10 ms uniform per direction: reorders at 1 kHz
LinkCondition lossy();    // 10 % Bernoulli loss on every stream

struct SuiteSettings {
  double push_N = 10.0;         // the operator's push = the steady contact force [N]
  double push_end_s = 15.0;     // end of the pure push phase [s]
  double settle_band = 0.10;    // |f - push| <= band * push counts as settled [-]
  double osc_window_s = 3.0;    // oscillation is counted in the last osc_window_s of each phase
  double osc_hysteresis = 0.05;  // crossings of mean +- hysteresis * push count [-]
  int osc_max_crossings = 3;    // more in a window = sustained oscillation
  double overshoot_max = 0.5;   // stable needs overshoot below this [-]
  double late_energy_max_J = 0.5;  // energy through the ports in the late push window [J]
};

struct PointResult {
  double rtt_s = 0.0;  // round-trip delay (both directions) [s]
  std::string condition;
  bool stabilizer = false;
  double overshoot = 0.0;          // (max |f_x| - push) / push over the push phase [-]
  double settling_time_s = -1.0;   // first contact -> last time outside the band; -1 = never
  int crossings_push = 0;          // in the last window of the push phase
  int crossings_slide = 0;         // in the last window of the slide phase
  double contact_fraction_late = 0.0;  // in contact over the late push window [-]
  double late_energy_J = 0.0;      // |in| + |out| through both ports, late push window [J]
  double observed_min_J = 0.0;     // min over time and ports of W = remote in - local out [J]
  double energy_in_J = 0.0;        // station + vehicle port, cumulative at the end [J]
  double dissipated_J = 0.0;       // by the passivity controller, both ports [J]
  double max_drift_m = 0.0;        // largest reference drift caused by the PC [m]
  double final_drift_m = 0.0;      // drift at the end [m]
  double f_late_mean_N = 0.0;      // mean |f_x| over the late push window [N]
  bool stable = false;
  std::string why;                 // first failed criterion, empty when stable
};

// The overrides of the deployed configs for one point (everything else is deployed): the
// suite's scenario and stiff wall, a perfect operator (the oscillation must come from the
// loop, not the hand), translation-only rate control, the link, the passivity mode.
// The keys (prefixes) point_overrides may change, by side; everything else runs as deployed
// (tests/guard checks it). Printed by the sweep.
struct NamedOverrides {
  std::vector<std::string> station, vehicle;
};
NamedOverrides named_overrides();

service::LockstepOverrides point_overrides(double rtt_s, const LinkCondition& c, bool stabilizer,
                                           std::uint64_t seed = 1);

// Runs one point. If f_trace is given it receives (t, f_x) of every step (for figures).
PointResult run_point(const sim::Scenario& scenario, double rtt_s, const LinkCondition& c,
                      bool stabilizer, const SuiteSettings& s = SuiteSettings{},
                      std::vector<std::pair<double, double>>* f_trace = nullptr);

// Largest delay d of the sorted points such that every point up to d is stable (-1 if the
// first one is not).
double max_stable_rtt(const std::vector<PointResult>& sorted_points);

// The suite's scenario and world, from TELEOP_SOURCE_DIR (or the source tree this was built from).
std::string scenario_path();
std::string world_path();

}  // namespace teleop::stability
