#include "devices/plugin/plugin_platform.hpp"

#include <teleop/driver_abi.h>

#include <algorithm>

#include "devices/plugin/pose_conversion.hpp"

namespace teleop::devices {

PluginPlatform::PluginPlatform(const PluginConfig& config, const std::string& config_file, double rate_hz)
    : driver_("vehicle platform 'plugin'", "platform", config, config_file) {
  const auto create = driver_.library.symbol<decltype(teleop_platform_create)>("teleop_platform_create");
  char error[512] = "";
  driver_.create([&] { return create(config.config_yaml.c_str(), rate_hz, error, sizeof error); }, error, sizeof error);
}

PluginPlatform::~PluginPlatform() = default;

PlatformReading PluginPlatform::read(double t) {
  teleop_platform_reading in{};
  in.q_WS[0] = 1.0;
  in.ok = 1;
  const bool called = driver_.read(t, &in);
  PlatformReading r;
  const bool pose_ok = to_pose(in.p_WS, in.q_WS, r.X_WS);
  r.v_W = Vec3(in.v_W[0], in.v_W[1], in.v_W[2]);
  r.w_S = Vec3(in.w_S[0], in.w_S[1], in.w_S[2]);
  r.wrench_ext_S = to_vec6(in.wrench_ext_S);
  r.in_contact = in.in_contact != 0;
  r.ok = called && !driver_.calls.faulted() && in.ok != 0 && pose_ok && r.v_W.allFinite() && r.w_S.allFinite() &&
         r.wrench_ext_S.allFinite() && !driver_.calls.last_write_failed();
  if (!r.ok) ++faults_;
  return r;
}

void PluginPlatform::write(double t, const PlatformCommand& command) {
  teleop_platform_command out{};
  std::copy(command.u_S.data(), command.u_S.data() + 6, out.u_S);
  from_pose(command.X_WSref, out.p_WSref, out.q_WSref);
  std::copy(command.v_ref_W.data(), command.v_ref_W.data() + 3, out.v_ref_W);
  std::copy(command.w_ref_Sref.data(), command.w_ref_Sref.data() + 3, out.w_ref_Sref);
  driver_.write(t, &out);
}

DeviceReport PluginPlatform::report() const {
  return {"plugin:" + driver_.library.path(), true, driver_.calls.figures(), faults_};
}

std::unique_ptr<VehiclePlatform> make_plugin_platform(const config::Map& device,
                                                      const std::optional<config::Map>& own,
                                                      const BackendContext& ctx) {
  return std::make_unique<PluginPlatform>(load_plugin_config(device, own), device.display_name(), ctx.rate_hz);
}

}  // namespace teleop::devices
