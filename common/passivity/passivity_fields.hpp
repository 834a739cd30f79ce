#pragma once
// The parameter list of the passivity controller (config/fields.hpp): the keys of
// `<side>.passivity` that both services load, docs/config.md lists and validate() names.

#include "config/fields.hpp"
#include "passivity/tdpa.hpp"

namespace teleop::passivity {

// `<side>.passivity`: the time-domain passivity controller of that side (default off).
template <class V>
void fields(V& v, PassivityParams& p) {
  namespace rule = config::rule;
  v.choice("mode", p.mode, {{"off", Mode::kOff}, {"observe", Mode::kObserve}, {"control", Mode::kControl}},
           "off, observe the energy only, or dissipate it");
  v("energy_reserve_J", p.energy_reserve_J, "J", rule::non_negative(), "initial energy credit per port");
  v("drift_return_rate", p.drift_return_rate, "1/s", rule::non_negative(), "vehicle: rate drift is returned at (0: never)");
  v("drift_return_speed_max", p.drift_return_speed_max, "m/s; rad/s", rule::non_negative(),
    "vehicle: fastest drift return per axis");
  v("drift_return_max_wrench", p.drift_return_max_wrench, "N; N m", rule::non_negative(),
    "vehicle: drift is returned only below this contact wrench norm");
}

}  // namespace teleop::passivity
