#pragma once
// Scenario scripts for the simulated operator: what the human intends to do with the handle,
// and when. Loaded strictly from YAML (deploy/scenarios/*.yaml) through its parameter list
// (sim/scenario_fields.hpp); every error names the file, the key, the value and the rule. The world the vehicle touches is not the operator's: it
// lives in the vehicle's configuration (sim/world.hpp).
//
// Time: intents are scheduled in trial-local time [s]. Trial k (0-based) starts at global
// time k * (duration_s + rest_s); after each trial the operator rests rest_s holding the
// handle passively (no intent). Axes are those of the handle idle frame M (aligned with the
// vehicle frame S), ordered [x, y, z, roll, pitch, yaw] = [linear; angular].

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "config/yaml_map.hpp"
#include "math/lie.hpp"
#include "sim/contact.hpp"
#include "sim/omav.hpp"

namespace teleop::sim {

enum class IntentKind {
  kHoldDisplacement,  // the human drives the handle to value * direction and holds it there
  kPush,              // the human applies a feed-forward wrench value * direction
  kRelease,           // hand off the handle: no human wrench, the device recenters alone
  kMultisine,         // identification excitation: per-axis sum of sines
};

enum class MultisineSignal {
  kForce,         // amplitudes in [N; N m], applied as feed-forward human wrench
  kDisplacement,  // amplitudes in [m; rad], tracked by the human's PD
};

struct Intent {
  double start_s = 0.0;  // trial-local start [s]
  double end_s = 0.0;    // trial-local end [s], exclusive
  IntentKind kind = IntentKind::kRelease;
  // Single-axis intents set axis (0..5) and direction = e_axis. Multi-axis intents set
  // direction (a per-axis weight, not normalised: units mix) and axis = -1.
  int axis = -1;
  Vec6 direction = Vec6::Zero();
  // hold_displacement: [m] or [rad]; push: [N] or [N m]. The per-axis target is
  // value * direction_i, i.e. the sign of value selects the positive/negative displacement.
  double value = 0.0;
  // Smooth (raised-cosine) onset and offset duration [s]; 0 = step.
  double ramp_s = 0.0;
  // Multisine only.
  MultisineSignal signal = MultisineSignal::kForce;
  Vec6 amplitudes = Vec6::Zero();  // bound on the peak of each axis' sum, units per signal
  std::array<std::vector<double>, 6> frequencies_hz;  // per axis [Hz]

  // value * direction (not enveloped), in M: [m; rad] or [N; N m].
  Vec6 target() const { return value * direction; }
};

struct Scenario {
  std::string name;
  std::string source;  // path the scenario was loaded from (for messages)
  double duration_s = 0.0;  // length of one trial [s]
  int trials = 1;
  double rest_s = 0.0;      // pause after each trial [s]
  std::vector<Intent> intents;  // sorted by start_s, non-overlapping
};

// Strict loaders through the parameter list (sim/scenario_fields.hpp). Throw
// config::ConfigError "<file>: '<key>' = <value> <rule>" on bad values, "<file>: unknown key
// '<key>'" on unknown ones and "<file>: missing required key '<key>'" on missing ones;
// load_scenario also "<path>: cannot open scenario file". `read_scenario` reads `m` (a whole
// file or an inline mapping) and leaves its unknown keys to m.finish().
Scenario read_scenario(const config::Map& m);
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name);

// trials * duration_s + (trials - 1) * rest_s [s].
double total_duration_s(const Scenario& s);

struct TrialTime {
  int trial = 0;         // 0-based; == trials once the scenario is over
  double t_local = 0.0;  // time since the trial started (since the end, once over) [s]
  bool resting = false;  // in the rest after the trial (or past the end)
};
TrialTime trial_time(const Scenario& s, double t);

// The intent active at global time t [s], or nullptr (rest, gaps, before 0, past the end).
const Intent* active_intent(const Scenario& s, double t);
// Axis of the active intent: its axis for single-axis hold/push intents, the axis of the
// largest |direction| entry for multi-axis ones, -1 when none, release or multisine.
int intended_axis(const Scenario& s, double t);
// Direction of the active hold/push intent (signed by value), zero otherwise.
Vec6 intended_direction(const Scenario& s, double t);

// Raised-cosine envelope in [0, 1] of an intent at trial-local time t_local [s].
double intent_envelope(const Intent& intent, double t_local);
// Per-axis multisine (Schroeder phases, each of n components with amplitude A/n so the sum
// never exceeds A), including the envelope.
Vec6 multisine_value(const Intent& intent, double t_local);

}  // namespace teleop::sim
