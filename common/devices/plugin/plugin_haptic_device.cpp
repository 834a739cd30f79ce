#include "devices/plugin/plugin_haptic_device.hpp"

#include <teleop/driver_abi.h>

#include <utility>

#include "devices/plugin/pose_conversion.hpp"

namespace teleop::devices {

PluginHapticDevice::PluginHapticDevice(const PluginConfig& config, const std::string& config_file, double rate_hz)
    : driver_("haptic device 'plugin'", "haptic", config, config_file) {
  const auto create = driver_.library.symbol<decltype(teleop_haptic_create)>("teleop_haptic_create");
  teleop_haptic_info info{1};
  char error[512] = "";
  driver_.create([&] { return create(config.config_yaml.c_str(), rate_hz, &info, error, sizeof error); }, error,
                 sizeof error);
  renders_force_ = info.renders_force != 0;
}

PluginHapticDevice::~PluginHapticDevice() = default;

HandleReading PluginHapticDevice::read(double t) {
  teleop_haptic_reading in{};
  in.q_MH[0] = 1.0;
  in.ok = 1;
  const bool called = driver_.read(t, &in);
  HandleReading r;
  const bool pose_ok = to_pose(in.p_MH, in.q_MH, r.X_MH);
  r.V_H = to_vec6(in.V_H);
  r.tau_H = to_vec6(in.tau_H);
  r.ok = called && !driver_.calls.faulted() && in.ok != 0 && pose_ok && r.V_H.allFinite() && r.tau_H.allFinite() &&
         !driver_.calls.last_write_failed();
  button_ = !called                              ? DeviceButton::kNone
            : in.button == TELEOP_BUTTON_ARM    ? DeviceButton::kArm
            : in.button == TELEOP_BUTTON_DISARM ? DeviceButton::kDisarm
                                                : DeviceButton::kNone;
  if (!r.ok) {
    ++faults_;
    if (button_ == DeviceButton::kArm) button_ = DeviceButton::kNone;  // disarm always passes
    r.X_MH = SE3{};  // an unusable reading never carries a deflection
  }
  return r;
}

void PluginHapticDevice::write(double t, const Wrench& tau_fb_M) { driver_.write(t, tau_fb_M.data()); }

DeviceButton PluginHapticDevice::button(double /*t*/) { return std::exchange(button_, DeviceButton::kNone); }

DeviceReport PluginHapticDevice::report() const {
  return {"plugin:" + driver_.library.path(), renders_force_, driver_.calls.figures(), faults_};
}

std::unique_ptr<HapticDevice> make_plugin_haptic(const config::Map& device, const std::optional<config::Map>& own,
                                                 const BackendContext& ctx) {
  return std::make_unique<PluginHapticDevice>(load_plugin_config(device, own), device.display_name(), ctx.rate_hz);
}

}  // namespace teleop::devices
