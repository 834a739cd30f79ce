#include "devices/simulated_vehicle.hpp"

#include <algorithm>

#include "config/vectors.hpp"

namespace teleop::devices {

SimulatedVehicle::SimulatedVehicle(SimulatedVehicleConfig config)
    : config_(config), omav_(config.omav, config.world.start), ft_(config.ft, config.world.tool) {}

PlatformReading SimulatedVehicle::read(double) {
  contact_ = config_.world.wall ? sim::contact(*config_.world.wall, config_.world.tool, omav_.state())
                          : sim::ContactResult{};
  PlatformReading r;
  r.X_WS = omav_.state().X_WS;
  r.v_W = omav_.state().v_W;
  r.w_S = omav_.state().w_S;
  r.wrench_ext_S = ft_.measure_at_com_S(contact_);
  r.in_contact = r.wrench_ext_S.head<3>().norm() > config_.contact_threshold_N;
  return r;
}

void SimulatedVehicle::write(double t, const PlatformCommand& command) {
  const double dt = has_last_write_ ? t - last_write_t_ : 0.0;
  last_write_t_ = t;
  has_last_write_ = true;
  double left = std::min(dt, 0.1);
  bool first = true;
  while (left > 1e-9) {
    const double h = std::min(left, 0.001);
    // Later sub-steps of a late cycle recompute contact and error from the advanced state.
    if (!first && config_.world.wall) contact_ = sim::contact(*config_.world.wall, config_.world.tool, omav_.state());
    const control::TrackingError e =
        first ? command.error
              : sim::tracking_error(omav_.state(), command.X_WSref, command.v_ref_W, command.w_ref_S);
    omav_.step(h, command.u_S, contact_.tau_ext_S, e);
    left -= h;
    first = false;
  }
}

std::optional<PlatformScene> SimulatedVehicle::scene() const {
  PlatformScene s;
  s.r_ST_S = config_.world.tool.r_ST_S;
  if (config_.world.wall) s.structure.push_back(plane_shape(config_.world.wall->normal_W, config_.world.wall->point_W));
  return s;
}

namespace {

sim::OmavParams read_plant(const std::optional<config::Map>& m, const control::ImpedanceParams& imp) {
  sim::OmavParams p;
  p.M_v = imp.M_v;
  p.D_v = imp.D_v;
  p.K_v = imp.K_v;
  p.mass_kg = imp.mass;
  p.inertia_diag_kgm2 = imp.J.diagonal();
  if (!m) return p;
  const auto model = config::one_of(*m, "model", m->get<std::string>("model", "ideal_impedance"),
                                    {"ideal_impedance", "rigid_body"});
  p.model = model == "rigid_body" ? sim::OmavParams::kRigidBody : sim::OmavParams::kIdealImpedance;
  p.wrench_max = config::get_positive_vec<6>(*m, "wrench_max", p.wrench_max);
  return p;
}

sim::FtSensorParams read_ft(const std::optional<config::Map>& m) {
  sim::FtSensorParams ft;
  if (!m) return ft;
  ft.noise_force_N = config::non_negative(*m, "noise_force_N", m->get<double>("noise_force_N", ft.noise_force_N));
  ft.noise_torque_Nm = config::non_negative(*m, "noise_torque_Nm", m->get<double>("noise_torque_Nm", ft.noise_torque_Nm));
  ft.seed = m->get<std::uint64_t>("seed", ft.seed);
  return ft;
}

}  // namespace

std::unique_ptr<VehiclePlatform> make_simulated_platform(const config::Map& device,
                                                         const std::optional<config::Map>& own,
                                                         const BackendContext& ctx) {
  SimulatedVehicleConfig c;
  std::string world = ctx.world.value_or("");
  if (own) {
    c.omav = read_plant(own->optional_child("plant"), ctx.vehicle_impedance);
    c.ft = read_ft(own->optional_child("ft_sensor"));
    c.contact_threshold_N =
        config::positive(*own, "contact_threshold_N", own->get<double>("contact_threshold_N", c.contact_threshold_N));
    if (!own->is_mapping("world")) {
      if (const std::string from_file = own->get<std::string>("world", ""); world.empty()) world = from_file;
    } else if (!world.empty()) {
      own->ignore("world");  // --world wins over the inline one
    } else {
      c.world = sim::read_world(own->child("world"));
      return std::make_unique<SimulatedVehicle>(c);
    }
  } else {
    c.omav = read_plant(std::nullopt, ctx.vehicle_impedance);
  }
  if (world.empty())
    throw config::ConfigError(device.display_name() + ": the simulated platform needs a world "
                              "('platform.simulated.world' or --world)");
  c.world = sim::load_world(world);
  return std::make_unique<SimulatedVehicle>(c);
}

}  // namespace teleop::devices
