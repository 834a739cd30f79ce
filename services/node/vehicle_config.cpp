#include "vehicle_config.hpp"

#include "config_helpers.hpp"

namespace teleop::service {

VehicleSetup load_vehicle(const config::Map& root, const CommandLine& cli) {
  VehicleSetup setup;
  VehicleConfig& c = setup.config;
  c.common = load_common(root, "vehicle", cli);
  c.core.vehicle_id = c.common.run.vehicle_id;

  const config::Map v = root.child("vehicle");
  c.state_rate_hz = config::positive(v, "state_rate_hz", v.get<double>("state_rate_hz", c.state_rate_hz));
  c.core.reference_timeout =
      config::positive(v, "reference_timeout_s", v.get<double>("reference_timeout_s", c.core.reference_timeout));
  c.core.extrapolate_reference = v.get<bool>("extrapolate_reference", c.core.extrapolate_reference);
  c.core.passivity = load_passivity(v, c.core.passivity);

  auto& imp = c.core.impedance;
  if (const auto m = v.optional_child("impedance")) {
    imp.M_v = get_positive_vec<6>(*m, "M", imp.M_v);
    imp.D_v = get_positive_vec<6>(*m, "D", imp.D_v);
    imp.K_v = get_positive_vec<6>(*m, "K", imp.K_v);
  }
  if (const auto m = v.optional_child("control")) {
    imp.force_limit_S = get_positive_vec<3>(*m, "force_limit", imp.force_limit_S);
    imp.torque_limit_S = get_positive_vec<3>(*m, "torque_limit", imp.torque_limit_S);
    imp.external_wrench_feedforward = m->get<bool>("external_wrench_feedforward", imp.external_wrench_feedforward);
  }
  if (const auto m = v.optional_child("model")) {
    imp.mass = config::positive(*m, "mass_kg", m->get<double>("mass_kg", imp.mass));
    imp.J = get_positive_vec<3>(*m, "inertia", imp.J.diagonal()).asDiagonal();
  }
  // The flight controller below the impedance law compensates gravity (the simulated one
  // does, sim/omav.hpp), so the law must not add it again.
  imp.g_W.setZero();
  const auto val = root.optional_child("validation");
  c.receive_timing = load_receive_timing(val, c.core.reference_timeout, "vehicle.reference_timeout_s");
  if (val) {
    if (const auto r = val->optional_child("reference")) load_motion_limits(*r, c.reference_limits);
  }
  c.link = load_link(root, {"feedback", "vehicle_state"});
  devices::BackendContext ctx;
  ctx.rate_hz = c.common.realtime.rate_hz;
  ctx.world = cli.world;
  ctx.vehicle_impedance = imp;
  setup.platform = devices::make_platform(root.child("platform"), ctx);
  root.finish();
  return setup;
}

}  // namespace teleop::service
