#include "devices/simulated_vehicle.hpp"

#include <algorithm>

#include "devices/simulated_fields.hpp"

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
              : sim::tracking_error(omav_.state(), command.X_WSref, command.v_ref_W, command.w_ref_Sref);
    omav_.step(h, command.u_S, contact_.wrench_ext_S, e);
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

// The plant the impedance law runs on renders the configured gains (vehicle.impedance, .model).
sim::OmavParams plant_of(const control::ImpedanceParams& imp) {
  sim::OmavParams p;
  p.M_v = imp.M_v;
  p.D_v = imp.D_v;
  p.K_v = imp.K_v;
  p.mass_kg = imp.mass;
  p.inertia_diag_kgm2 = imp.J.diagonal();
  return p;
}

}  // namespace

std::unique_ptr<VehiclePlatform> make_simulated_platform(const config::Map& device,
                                                         const std::optional<config::Map>& own,
                                                         const BackendContext& ctx) {
  SimulatedVehicleConfig c;
  c.omav = plant_of(ctx.vehicle_impedance);
  if (own) config::read(*own, c, [](auto& v, SimulatedVehicleConfig& s) { simulated_platform_fields(v, s); });
  const FileOrInline world = file_or_inline(device, own, "simulated", kWorldKey, ctx.world);
  if (world.is_inline) {
    c.world = sim::read_world(own->child(world.name));
  } else if (world.file.empty()) {
    throw config::ConfigError(device.display_name() + ": the simulated platform needs a world ('" + world.key +
                              "' or --world)");
  } else {
    c.world = sim::load_world(world.file);
  }
  return std::make_unique<SimulatedVehicle>(c);
}

std::vector<config::FieldDoc> simulated_platform_keys(const std::string& prefix) {
  SimulatedVehicleConfig c;
  auto rows = config::document(prefix, [&](auto& v) { simulated_platform_fields(v, c); });
  rows.insert(rows.begin(), {prefix + kWorldKey, "file or section", "", "", "required (or --world)",
                             "the world: deploy/worlds/*.yaml (keys below under world.), or the mapping inline"});
  sim::World w;
  math::Vec4 q(1, 0, 0, 0);
  for (auto& r : config::document(prefix + kWorldKey + ".", [&](auto& v) { sim::fields(v, w, q); })) rows.push_back(r);
  return rows;
}

}  // namespace teleop::devices
