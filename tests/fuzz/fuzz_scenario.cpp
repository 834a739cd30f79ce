// Fuzz target: the scenario loader (sim/scenario.hpp, sim::parse_scenario) and the
// functions the simulated operator evaluates on what it loaded.
//
// Input: YAML text. Oracles besides the sanitizers:
//   * scenario.hpp's contract: every problem is a std::runtime_error whose message starts
//     with the source name (yaml-cpp's own exceptions derive from runtime_error, so the
//     prefix is what tells ours from an escaped one);
//   * a loaded scenario keeps its documented invariants (positive trial length, trials >= 1,
//     intents sorted and non-overlapping inside the trial, axis in -1..5) and evaluating it
//     at any time gives finite values and envelopes in [0, 1].

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <typeinfo>

#include "fuzz_support.hpp"
#include "sim/scenario.hpp"

namespace teleop::fuzz {
namespace {

const std::string kName = "fuzz_scenario.yaml";

void check_loaded(const sim::Scenario& s) {
  if (!(s.duration_s > 0) || !std::isfinite(s.duration_s)) finding("duration_s %g accepted", s.duration_s);
  if (s.trials < 1) finding("trials %d accepted", s.trials);
  if (!(s.rest_s >= 0) || !std::isfinite(s.rest_s)) finding("rest_s %g accepted", s.rest_s);
  const double total = sim::total_duration_s(s);
  if (!std::isfinite(total)) finding("total duration is not finite");
  double previous_end = -INFINITY;
  for (const sim::Intent& i : s.intents) {
    if (!(i.start_s >= 0 && i.start_s < i.end_s && i.end_s <= s.duration_s))
      finding("intent [%g, %g) outside the %g s trial or empty", i.start_s, i.end_s, s.duration_s);
    if (i.start_s < previous_end) finding("intents overlap or are not sorted at %g s", i.start_s);
    previous_end = i.end_s;
    if (i.axis < -1 || i.axis > 5) finding("intent axis %d", i.axis);
    if (!i.direction.allFinite() || !i.amplitudes.allFinite() || !std::isfinite(i.value) ||
        !std::isfinite(i.ramp_s) || i.ramp_s < 0)
      finding("intent with non-finite or negative parameters accepted");
  }
  // Probe: the ends of each intent, their midpoints and a few global times.
  auto probe = [&](double t) {
    const sim::TrialTime tt = sim::trial_time(s, t);
    if (!std::isfinite(tt.t_local) || tt.trial < 0 || tt.trial > s.trials)
      finding("trial_time(%g) = trial %d, t_local %g", t, tt.trial, tt.t_local);
    const sim::Intent* active = sim::active_intent(s, t);
    const int axis = sim::intended_axis(s, t);
    if (axis < -1 || axis > 5) finding("intended_axis(%g) = %d", t, axis);
    if (!sim::intended_direction(s, t).allFinite()) finding("intended_direction(%g) not finite", t);
    if (active) {
      const double e = sim::intent_envelope(*active, tt.t_local);
      if (!(e >= 0.0 && e <= 1.0)) finding("envelope %g at %g s", e, t);
      if (active->kind == sim::IntentKind::kMultisine) {
        const math::Vec6 m = sim::multisine_value(*active, tt.t_local);
        if (!m.allFinite()) finding("multisine not finite at %g s", t);
        for (int k = 0; k < 6; ++k) {
          if (std::fabs(m[k]) > std::fabs(active->amplitudes[k]) * (1 + 1e-9) + 1e-12)
            finding("multisine axis %d = %g exceeds its amplitude %g", k, m[k], active->amplitudes[k]);
        }
      }
    }
  };
  for (double t : {-1.0, 0.0, 0.5 * total, total, total + 1.0}) probe(t);
  int probes = 0;
  for (const sim::Intent& i : s.intents) {
    if (++probes > 64) break;  // bound the work per input
    probe(i.start_s);
    probe(0.5 * (i.start_s + i.end_s));
    probe(i.start_s + i.ramp_s);
  }
}

}  // namespace
}  // namespace teleop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleop;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    fuzz::check_loaded(sim::parse_scenario(text, fuzz::kName));
  } catch (const std::runtime_error& e) {
    if (!fuzz::starts_with(e.what(), fuzz::kName + ":"))
      fuzz::finding("parse_scenario threw %s without the source name: '%s'", typeid(e).name(), e.what());
  } catch (const std::exception& e) {
    fuzz::finding("parse_scenario threw %s, not runtime_error: '%s'", typeid(e).name(), e.what());
  } catch (...) {
    fuzz::finding("parse_scenario threw a non-std exception");
  }
  return 0;
}
