#include "vehicle_config.hpp"

#include "config_helpers.hpp"
#include "sim/scenario.hpp"

namespace teleop::service {

VehicleConfig load_vehicle_config(const CommandLine& cli) {
  const config::Map root = config::Map::load_file(cli.config_path);
  VehicleConfig c;
  c.common = load_common(root, "vehicle", cli);
  const config::Map dds = root.child("dds");
  c.reference_qos = load_stream_qos(dds, "reference", c.reference_qos);
  c.feedback_qos = load_stream_qos(dds, "feedback", c.feedback_qos);
  c.state_qos = load_stream_qos(dds, "state", c.state_qos);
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
  auto& plant = c.platform.omav;
  plant.M_v = imp.M_v;  // the ideal plant renders exactly what the controller is tuned for
  plant.D_v = imp.D_v;
  plant.K_v = imp.K_v;
  if (const auto m = v.optional_child("plant")) {
    const auto model = config::one_of(*m, "model", m->get<std::string>("model", "ideal_impedance"),
                                      {"ideal_impedance", "rigid_body"});
    plant.model = model == "rigid_body" ? sim::OmavParams::kRigidBody : sim::OmavParams::kIdealImpedance;
    plant.mass_kg = config::positive(*m, "mass_kg", m->get<double>("mass_kg", plant.mass_kg));
    plant.inertia_diag_kgm2 = get_positive_vec<3>(*m, "inertia", plant.inertia_diag_kgm2);
    plant.wrench_max = get_positive_vec<6>(*m, "wrench_max", plant.wrench_max);
  }
  // The controller's plant model is the plant's; the simulated flight controller already
  // compensates gravity (sim/omav.hpp), so the impedance law must not add it again.
  imp.mass = plant.mass_kg;
  imp.J = plant.inertia_diag_kgm2.asDiagonal();
  imp.g_W.setZero();
  if (const auto m = v.optional_child("ft_sensor")) {
    auto& ft = c.platform.ft;
    ft.noise_force_N = config::non_negative(*m, "noise_force_N", m->get<double>("noise_force_N", ft.noise_force_N));
    ft.noise_torque_Nm =
        config::non_negative(*m, "noise_torque_Nm", m->get<double>("noise_torque_Nm", ft.noise_torque_Nm));
    ft.seed = m->get<std::uint64_t>("seed", ft.seed);
  }
  const auto val = root.optional_child("validation");
  c.writer_handover_ns = load_writer_handover(val, c.core.reference_timeout, "vehicle.reference_timeout_s");
  if (val) {
    if (const auto r = val->optional_child("reference")) {
      auto& l = c.reference_limits;
      l.position_abs_max_m =
          config::positive(*r, "position_abs_max_m", r->get<double>("position_abs_max_m", l.position_abs_max_m));
      l.linear_speed_max_mps =
          config::positive(*r, "linear_speed_max_mps", r->get<double>("linear_speed_max_mps", l.linear_speed_max_mps));
      l.angular_speed_max_radps = config::positive(
          *r, "angular_speed_max_radps", r->get<double>("angular_speed_max_radps", l.angular_speed_max_radps));
    }
  }
  c.link = load_link(root, {"feedback", "vehicle_state"});
  root.finish();

  // The world comes with the scenario (a wall, the initial pose); none = free flight at the origin.
  if (!c.common.run.scenario.empty()) {
    try {
      const sim::Scenario s = sim::load_scenario(c.common.run.scenario);
      c.platform.wall = s.wall;
      c.platform.tool = s.tool;
      if (s.initial_vehicle) c.platform.initial = *s.initial_vehicle;
    } catch (const std::exception& e) {
      throw config::ConfigError(e.what());
    }
  }
  return c;
}

}  // namespace teleop::service
