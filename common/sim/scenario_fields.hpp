#pragma once
// The parameter list of a scenario script (config/fields.hpp): every key of
// deploy/scenarios/*.yaml (or of the inline `haptic.simulated.scenario` mapping), read by
// sim::read_scenario and listed in docs/config.md. An intent reads only the keys of its kind:
// a key of another kind is an unknown key.

#include <optional>
#include <string>
#include <vector>

#include "config/fields.hpp"
#include "sim/scenario.hpp"

namespace teleop::sim {

// What an intent's keys hold while it loads, before they become the Intent's members.
struct IntentKeys {
  std::optional<int> axis;
  std::optional<Vec6> direction;
  std::vector<std::vector<double>> frequencies_hz;
};

// The checks between an intent's keys, after they were read; they name the keys by `paths`
// and throw std::invalid_argument "'<key>' = <value> <rule>".
void check_interval(const Intent& in, const config::FieldPaths& paths);
void check_directed(Intent& in, const IntentKeys& k, const config::FieldPaths& paths);
void check_multisine(Intent& in, const IntentKeys& k, const config::FieldPaths& paths);

inline bool non_empty(const std::string& s) { return !s.empty(); }
inline bool is_directed(IntentKind k) { return k == IntentKind::kHoldDisplacement || k == IntentKind::kPush; }

// One intent; `previous_end_s` is the end of the intent before it (nullptr for the first).
template <class V>
void fields(V& v, Intent& in, IntentKeys& k, const Scenario& s, const double* previous_end_s) {
  namespace rule = config::rule;
  v.required_choice("kind", in.kind,
                    {{"hold_displacement", IntentKind::kHoldDisplacement}, {"push", IntentKind::kPush},
                     {"release", IntentKind::kRelease}, {"multisine", IntentKind::kMultisine}},
                    "hold the handle displaced, push it, let go, or excite it (identification)");
  v("start_s", in.start_s, "s",
    rule::required() & rule::non_negative() & (previous_end_s ? rule::not_below(*previous_end_s) : rule::any()),
    "trial-local start, not before the previous intent's end");
  v("end_s", in.end_s, "s", rule::required() & rule::above(in.start_s) & rule::not_above(s.duration_s),
    "trial-local end (exclusive)");
  v("ramp_s", in.ramp_s, "s", rule::non_negative(), "raised-cosine onset and offset, at most half the intent (0: a step)");
  v.validate([&](const std::string&) { check_interval(in, v.paths()); });
  v.when(is_directed(in.kind), "hold_displacement, push", [&](auto& d) {
    d("axis", config::Optional<int>{k.axis}, "", rule::in(0, 5), "the one axis [x y z roll pitch yaw]; or direction");
    d("direction", config::Optional<Vec6>{k.direction}, "", rule::any(),
      "a weight per axis, not normalised; or axis");
    d("value", in.value, "m; rad or N; N m", rule::required(),
      "hold_displacement: the displacement, push: the wrench, times the direction; within 1 m / 1 rad held");
    d.validate([&](const std::string&) { check_directed(in, k, d.paths()); });
  });
  v.when(in.kind == IntentKind::kMultisine, "multisine", [&](auto& m) {
    m.choice("signal", in.signal, {{"force", MultisineSignal::kForce}, {"displacement", MultisineSignal::kDisplacement}},
             "force: a feed-forward wrench; displacement: tracked by the operator's PD");
    m("amplitudes", in.amplitudes, "N; N m or m; rad", rule::required() & rule::non_negative(),
      "bound on the peak of each axis' sum (displacement: within 1 m / 1 rad)");
    m("frequencies_hz", k.frequencies_hz, "Hz", rule::required(),
      "6 lists, one per axis, each frequency in (0, 50]; not empty where the amplitude is > 0");
    m.validate([&](const std::string&) { check_multisine(in, k, m.paths()); });
  });
}

template <class V>
void fields(V& v, Scenario& s) {
  namespace rule = config::rule;
  v("name", s.name, "", rule::required() & rule::text(non_empty, "a non-empty string"), "shown in logs");
  v("duration_s", s.duration_s, "s", rule::required() & rule::positive(), "length of one trial");
  v("trials", s.trials, "", rule::in(1, 100000), "how often the trial runs");
  v("rest_s", s.rest_s, "s", rule::non_negative(), "hands off after each trial");
  const double* previous_end_s = nullptr;
  v.required_list("intents", s.intents, "what the operator does, in time order, not overlapping",
                  [&](auto& o, Intent& in) {
                    IntentKeys k;
                    fields(o, in, k, s, previous_end_s);
                    previous_end_s = &in.end_s;
                  });
}

}  // namespace teleop::sim
