#pragma once
// Stability suite: one push-and-slide run in lockstep per (round-trip delay, link condition,
// passivity mode), reduced to the figures that decide whether the contact is stable:
// contact-force overshoot, settling time, sustained oscillation after settling (hysteresis
// zero crossings of the force about its late mean), the energy the passivity observer sees
// at the two link ports, and the drift the passivity controller causes. Shared by the sweep
// program, its benchmark and the gtests.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>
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

// A way of keeping the contact loop stable over the delay (a config choice of the services):
// the passivity controller (passivity.mode control on both ports, else observe) and the
// station's delay-scaled rate control (rate_control.delay_scaling.enabled).
struct Method {
  std::string name;  // "paper", "tdpa", "scaled", "scaled+tdpa"
  bool tdpa = false;
  bool delay_scaling = false;
};
std::vector<Method> methods();                // the four above
Method method(const std::string& name);       // throws std::invalid_argument naming the choices

struct Point;

// The vehicle a point runs on. Default: the deployed (analytic) plant against the suite's
// wall. Another plant (e.g. the MuJoCo vehicle, tests/mujoco/mujoco_plant.hpp) gives config
// layers that go over the point's vehicle overrides, built from the point (its wall
// stiffness is the plant's contact stiffness); the run, the trace and the criteria stay the
// suite's, in lockstep (run_point) and over DDS (dds_point.hpp).
struct Plant {
  std::string name = "analytic";
  std::function<std::vector<std::pair<std::string, std::string>>(const Point&)> vehicle_layers;  // empty: none
};

// One point of the sweep.
struct Point {
  double rtt_s = 0.0;               // round-trip delay (split evenly between directions) [s]
  LinkCondition link = clean();
  Method method;                    // default: the paper's method (observer only)
  double wall_N_per_m = 10000.0;    // wall stiffness (the suite's world otherwise) [N/m]
  std::uint64_t seed = 1;
  double reference_rtt_s = 0.0;     // delay scaling's reference round trip; 0 = the deployed one [s]
  Plant plant{};                    // default: the analytic plant
};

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
  Point point;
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
  // Transparency: mean interaction force rendered on the handle along x_M over the same
  // window [N], and its relative error against the contact force, |rendered - f| / f [-].
  double f_rendered_late_mean_N = 0.0;
  double transparency_error = 0.0;
  double min_delay_scale = 1.0;    // smallest rate-command scale once a round trip was measured [-]
  bool stable = false;
  std::string why;                 // first failed criterion, empty when stable
};

// The overrides of the deployed configs for one point (everything else is deployed): the
// suite's scenario and stiff wall, a perfect operator (the oscillation must come from the
// loop, not the hand), translation-only rate control, the link, the passivity mode.
// The keys (prefixes) point_overrides may change, by side, on the analytic plant; everything
// else runs as deployed (tests/guard checks it). Printed by the sweep. Another plant's layers
// come after them (Plant).
struct NamedOverrides {
  std::vector<std::string> station, vehicle;
};
NamedOverrides named_overrides();

service::LockstepOverrides point_overrides(const Point& p);

// What a run of a point leaves to judge it by, in scenario time (0 = the first arming): per
// step the contact force along the push (> 0 pushing) [N], the interaction force rendered on
// the handle along x_M [N], true contact, and the cumulative |in| + |out| energy through both
// link ports [J]; plus the run's passivity and delay-scaling aggregates. Filled by run_point
// (lockstep) or from two services' recordings (over DDS).
struct Trace {
  std::vector<double> t, f_x, f_rendered_x, energy_J;
  std::vector<unsigned char> in_contact;
  double observed_min_J = 0.0;  // min over time and ports of W = remote in - local out [J]
  double max_drift_m = 0.0, final_drift_m = 0.0;
  double energy_in_J = 0.0, dissipated_J = 0.0;
  double min_delay_scale = 1.0;
  void add(double t_s, double f, double f_rendered, bool contact, double energy);
  void reserve(std::size_t n) {
    for (auto* v : {&t, &f_x, &f_rendered_x, &energy_J}) v->reserve(n);
    in_contact.reserve(n);
  }
};

// The suite's criteria applied to a trace (see tests/stability/README.md).
PointResult evaluate(const Point& p, const Trace& trace, const SuiteSettings& s = SuiteSettings{});

// Runs one point. If f_trace is given it receives (t, f_x) of every step (for figures).
PointResult run_point(const sim::Scenario& scenario, const Point& p, const SuiteSettings& s = SuiteSettings{},
                      std::vector<std::pair<double, double>>* f_trace = nullptr);

// Largest delay d of the sorted points such that every point up to d is stable (-1 if the
// first one is not).
double max_stable_rtt(const std::vector<PointResult>& sorted_points);

// The suite's scenario and world, from TELEOP_SOURCE_DIR (or the source tree this was built from).
std::string scenario_path();
std::string world_path();

}  // namespace teleop::stability
