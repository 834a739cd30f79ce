#include "passivity/tdpa.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "passivity/passivity_fields.hpp"

namespace teleop::passivity {
namespace {

// Books the step's power and returns W after it.
double book(PortState& state, double power_W, double remote_in_J, double dt) {
  if (power_W >= 0.0) {
    state.energy_in_J += power_W * dt;
  } else {
    state.energy_out_J -= power_W * dt;
  }
  return remote_in_J - state.energy_out_J;
}

// Energy the port may still let out this step [J]: never negative, so a budget already
// overdrawn (e.g. before the PC was switched on) stops the output rather than asking the
// damper to pull energy back in.
double budget(const PassivityParams& params, const PortState& state, double remote_in_J) {
  return std::max(0.0, remote_in_J + params.energy_reserve_J - state.energy_out_J);
}

void require(bool ok, const std::string& key, double value, const char* rule) {
  if (ok) return;
  std::ostringstream m;
  m << key << " = " << value << ' ' << rule;
  throw std::invalid_argument(m.str());
}

}  // namespace

std::string to_string(Mode mode) {
  switch (mode) {
    case Mode::kOff: return "off";
    case Mode::kObserve: return "observe";
    case Mode::kControl: return "control";
  }
  return "off";
}

Mode mode_from_string(const std::string& text, const std::string& key) {
  if (text == "off") return Mode::kOff;
  if (text == "observe") return Mode::kObserve;
  if (text == "control") return Mode::kControl;
  throw std::invalid_argument("'" + key + "' = '" + text + "' must be one of off, observe, control");
}

void validate(const PassivityParams& p, const std::string& prefix) {
  PassivityParams named = p;  // the keys of its members, from the parameter list
  const config::FieldPaths key = config::paths_of(prefix + ".", [&](auto& v) { fields(v, named); });
  require(std::isfinite(p.min_norm) && p.min_norm > 0.0, prefix + ".min_norm", p.min_norm, "must be > 0");
  for (const double* m : {&named.energy_reserve_J, &named.drift_return_rate, &named.drift_return_speed_max,
                          &named.drift_return_max_wrench})
    require(std::isfinite(*m) && *m >= 0.0, key.at(m), *m, "must be >= 0");
}

Wrench force_port_step(const PassivityParams& params, PortState& state, const Wrench& F_link_M,
                       const Twist& xi_cmd_Sref, double remote_in_J, double dt, PortStep* step) {
  PortStep s;
  Wrench F = F_link_M;
  if (params.mode == Mode::kOff || !(dt > 0.0)) {
    if (step) *step = s;
    return F;
  }
  const double out_J = F.dot(xi_cmd_Sref) * dt;  // > 0: the link gives energy to the handle side
  if (params.mode == Mode::kControl && out_J > 0.0) {
    const double allowed_J = budget(params, state, remote_in_J);
    const double xi_sq = xi_cmd_Sref.squaredNorm();
    if (out_J > allowed_J && xi_sq > params.min_norm * params.min_norm) {
      s.damping = (out_J - allowed_J) / (xi_sq * dt);
      F -= s.damping * xi_cmd_Sref;
      s.dissipated_J = out_J - allowed_J;
      state.dissipated_J += s.dissipated_J;
      ++state.active_steps;
    }
  }
  s.power_W = -F.dot(xi_cmd_Sref);
  s.observed_J = book(state, s.power_W, remote_in_J, dt);
  if (step) *step = s;
  return F;
}

Twist flow_port_step(const PassivityParams& params, PortState& state, const Twist& xi_link_S,
                     const Wrench& f_S, double remote_in_J, double dt, PortStep* step) {
  PortStep s;
  Twist xi = xi_link_S;
  if (params.mode == Mode::kOff || !(dt > 0.0)) {
    if (step) *step = s;
    return xi;
  }
  const double out_J = -f_S.dot(xi) * dt;  // > 0: the link does work on the vehicle side
  if (params.mode == Mode::kControl && out_J > 0.0) {
    const double allowed_J = budget(params, state, remote_in_J);
    const double f_sq = f_S.squaredNorm();
    if (out_J > allowed_J && f_sq > params.min_norm * params.min_norm) {
      s.damping = (out_J - allowed_J) / (f_sq * dt);
      xi += s.damping * f_S;
      s.dissipated_J = out_J - allowed_J;
      state.dissipated_J += s.dissipated_J;
      ++state.active_steps;
    }
  }
  s.power_W = f_S.dot(xi);
  s.observed_J = book(state, s.power_W, remote_in_J, dt);
  if (step) *step = s;
  return xi;
}

Twist flow_port_step_with_drift(const PassivityParams& params, PortState& state,
                                DriftState& drift, const Twist& xi_received_S, const Wrench& f_S,
                                double remote_in_J, double dt, PortStep* step) {
  Twist xi = xi_received_S;
  if (params.mode == Mode::kControl && params.drift_return_rate > 0.0 && dt > 0.0 &&
      f_S.norm() < params.drift_return_max_wrench) {
    Twist ret = -params.drift_return_rate * drift.drift_S;
    for (int i = 0; i < 6; ++i) {
      ret[i] = std::clamp(ret[i], -params.drift_return_speed_max, params.drift_return_speed_max);
    }
    // The return is spent only if it fits in the budget as is; otherwise the received twist
    // alone goes to the PC (a return cut by the damper would only add drift elsewhere).
    const Twist candidate = xi + ret;
    const double out_J = -f_S.dot(candidate) * dt;
    if (out_J <= 0.0 || out_J <= budget(params, state, remote_in_J)) xi = candidate;
  }
  const Twist applied = flow_port_step(params, state, xi, f_S, remote_in_J, dt, step);
  if (params.mode == Mode::kControl) {
    drift.drift_S += (applied - xi_received_S) * dt;
    drift.max_drift_m = std::max(drift.max_drift_m, drift.drift_S.head<3>().norm());
    drift.max_drift_rad = std::max(drift.max_drift_rad, drift.drift_S.tail<3>().norm());
  }
  return applied;
}

}  // namespace teleop::passivity
