#include "vehicle_config.hpp"

#include "vehicle_fields.hpp"

namespace teleop::service {

VehicleSetup load_vehicle(const config::Map& root, const CommandLine& cli) {
  VehicleSetup setup;
  VehicleConfig& c = setup.config;
  config::read(root, c, [](auto& v, VehicleConfig& s) { fields(v, s); });
  load_dds(root, cli, c.common);
  apply_command_line(cli, c.common);
  c.core.vehicle_id = c.common.run.vehicle_id;
  c.receive_timing.late_after_ns = static_cast<std::int64_t>(std::llround(c.core.reference_timeout * 1e9));
  // The flight controller below the impedance law compensates gravity (the simulated one
  // does, sim/omav.hpp), so the law must not add it again.
  c.core.impedance.g_W.setZero();
  devices::BackendContext ctx;
  ctx.rate_hz = c.common.realtime.rate_hz;
  ctx.world = cli.world;
  ctx.vehicle_impedance = c.core.impedance;
  setup.platform = devices::make_platform(root.child(devices::kPlatformSection), ctx);
  root.finish();
  return setup;
}

}  // namespace teleop::service
