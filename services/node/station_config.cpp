#include "station_config.hpp"

#include "station_fields.hpp"

namespace teleop::service {

StationSetup load_station(const config::Map& root, const CommandLine& cli) {
  StationSetup setup;
  StationConfig& c = setup.config;
  config::read(root, c, [](auto& v, StationConfig& s) { fields(v, s); });
  load_dds(root, cli, c.common);
  apply_command_line(cli, c.common);
  c.core.vehicle_id = c.common.run.vehicle_id;
  c.receive_timing.late_after_ns = static_cast<std::int64_t>(std::llround(c.core.feedback_timeout * 1e9));
  devices::BackendContext ctx;
  ctx.rate_hz = c.common.realtime.rate_hz;
  ctx.scenario = cli.scenario;
  setup.device = devices::make_haptic(root.child(devices::kHapticSection), ctx);
  root.finish();
  return setup;
}

}  // namespace teleop::service
