#pragma once
// Config sections both services read the same way (passivity, writer handover).

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "config/vectors.hpp"
#include "config/yaml_map.hpp"
#include "math/lie.hpp"
#include "passivity/tdpa.hpp"
#include "safety/validation.hpp"

namespace teleop::service {

using config::get_positive_vec;
using config::get_vec;

// `<section>.passivity`: the time-domain passivity controller of that side (default off).
//   passivity: {mode: off|observe|control, energy_reserve_J: 0.6,
//               drift_return_rate: 0.5, drift_return_speed_max: 0.05,   # vehicle only
//               drift_return_max_wrench: 1.0}
inline passivity::PassivityParams load_passivity(const config::Map& section,
                                                 passivity::PassivityParams p = {}) {
  const auto m = section.optional_child("passivity");
  if (!m) return p;
  const auto mode = config::one_of(*m, "mode", m->get<std::string>("mode", passivity::to_string(p.mode)),
                                   {"off", "observe", "control"});
  p.mode = passivity::mode_from_string(mode, m->path("mode"));
  p.energy_reserve_J = config::non_negative(*m, "energy_reserve_J", m->get<double>("energy_reserve_J", p.energy_reserve_J));
  p.drift_return_rate = config::non_negative(*m, "drift_return_rate", m->get<double>("drift_return_rate", p.drift_return_rate));
  p.drift_return_speed_max =
      config::non_negative(*m, "drift_return_speed_max", m->get<double>("drift_return_speed_max", p.drift_return_speed_max));
  p.drift_return_max_wrench =
      config::non_negative(*m, "drift_return_max_wrench", m->get<double>("drift_return_max_wrench", p.drift_return_max_wrench));
  try {
    passivity::validate(p, m->path("").substr(0, m->path("").size() - 1));
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(section.display_name() + ": " + e.what());
  }
  return p;
}

// `validation.<stream>.{position_abs_max_m, linear_speed_max_mps, angular_speed_max_radps}`:
// the motion limits of a received pose stream (safety::ReferenceLimits, safety::StateLimits).
template <class Limits>
void load_motion_limits(const config::Map& m, Limits& l) {
  l.position_abs_max_m = config::positive(m, "position_abs_max_m", m.get<double>("position_abs_max_m", l.position_abs_max_m));
  l.linear_speed_max_mps =
      config::positive(m, "linear_speed_max_mps", m.get<double>("linear_speed_max_mps", l.linear_speed_max_mps));
  l.angular_speed_max_radps =
      config::positive(m, "angular_speed_max_radps", m.get<double>("angular_speed_max_radps", l.angular_speed_max_radps));
}

// The receive timing of an incoming stream whose watchdog timeout is `watchdog_key` =
// `watchdog_s`. `validation.writer_handover_s` (safety::WriterSession): how long the session
// writer must be silent before another writer is heard. It must exceed the watchdog timeout,
// so the receiver is in its safe state before a new writer can command it. A sample is late
// (safety::LateFilter) when it waited more than the watchdog timeout longer than the
// stream's fastest recent samples: the age at which the watchdog gives a stream up is the
// one at which a sample is given up.
inline safety::ReceiveTiming load_receive_timing(const std::optional<config::Map>& validation, double watchdog_s,
                                                 const std::string& watchdog_key) {
  double s = static_cast<double>(safety::WriterSession::kDefaultHandoverNs) * 1e-9;
  if (validation) {
    s = config::positive(*validation, "writer_handover_s", validation->get<double>("writer_handover_s", s));
    validation->check("writer_handover_s", s > watchdog_s && s <= 60.0, s,
                      "must be > " + watchdog_key + " (" + std::to_string(watchdog_s) + " s) and <= 60 s");
  } else if (s <= watchdog_s) {
    throw config::ConfigError("validation.writer_handover_s (default " + std::to_string(s) + " s) must be > " +
                              watchdog_key + " (" + std::to_string(watchdog_s) + " s): set it");
  }
  return {static_cast<std::int64_t>(std::llround(s * 1e9)), static_cast<std::int64_t>(std::llround(watchdog_s * 1e9))};
}

}  // namespace teleop::service
