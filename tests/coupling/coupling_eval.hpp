#pragma once
// Lockstep evaluation of the decoupling aids (station/decoupling.hpp) against the paper's
// plain method: runs a scenario through the whole loop (operator on the haptic arm, station,
// link, vehicle) and measures, per intent, the off-axis coupling of the reference twist with
// the scenario's intent as ground truth (station/coupling_metrics.hpp), the on-axis time to
// reach the commanded speed, and, for multi-axis intents, the angle between the commanded
// direction and the direction the reference actually took.

#include <string>
#include <vector>

#include "lockstep_host.hpp"
#include "sim/scenario.hpp"
#include "station/coupling_metrics.hpp"

namespace teleop::coupling_eval {

enum class Method {
  kPlain,            // the paper: no aid
  kAdaptive,         // (a) adaptive recentering stiffness
  kSnap,             // (b) dominant-set snapping with hysteresis
  kAdaptiveSnap,     // (a) + (b)
  kLockTranslation,  // (c) translation-only lock for the whole run (forbids rotation)
};
inline constexpr Method kAllMethods[] = {Method::kPlain, Method::kAdaptive, Method::kSnap,
                                         Method::kAdaptiveSnap, Method::kLockTranslation};
const char* name(Method m);
// The `decoupling:` section of the station config for a method (an overlay of the deployed one).
std::string decoupling_for(Method m);

// The commanded on-axis speed whose first crossing is timed, as a fraction of the intent's
// target times the rate gain ([m/s] or [rad/s]): the plain method's steady state is ~0.86
// (translation) and ~0.8 (rotation) of the target against the recentering spring.
inline constexpr double kSpeedFraction = 0.7;
// Off-axis ratios are taken from this long after each intent starts [s]: the lightly damped
// handle (paper Table I admittance) still rings from the previous axis for about a second
// after a 1 s gap, which a perfect operator would otherwise show as "coupling". Time to
// speed is measured from the intent's start.
inline constexpr double kSettleS = 1.0;

struct DirectionResult {
  std::size_t intent = 0;  // index into the scenario's intents
  int trial = 0;
  double angle_deg = 0.0;  // between the mean reference twist and the intended direction
  // Mean reference twist along the intended direction / |intended command| [-].
  double speed_fraction = 0.0;
};

struct RunResult {
  std::vector<station::SegmentCoupling> segments;  // single-axis intents (intent = truth)
  std::vector<DirectionResult> directions;         // multi-axis intents
};

struct RunOptions {
  std::string operator_model = "paper_like";  // haptic.simulated.operator.model
  std::uint64_t seed = 1;
  int trials = -1;  // > 0: overrides the scenario's trial count
  std::string trace_csv;  // non-empty: per-step t, u, intent, aid weights to this file
};

// Throws std::runtime_error if the scenario cannot be loaded.
sim::Scenario load(const std::string& deploy_relative_path);
RunResult run(const sim::Scenario& scenario, Method method, const RunOptions& options);

// Per axis over a set of runs (mean and std over all their segments).
station::CouplingSummary summarise(const std::vector<RunResult>& runs);
// Mean over runs and multi-axis intents of the angle [deg]; max too.
double mean_angle_deg(const std::vector<RunResult>& runs);
double max_angle_deg(const std::vector<RunResult>& runs);
double mean_speed_fraction(const std::vector<RunResult>& runs);

}  // namespace teleop::coupling_eval
