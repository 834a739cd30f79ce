#include "devices/plugin/plugin_haptic_device.hpp"

#include <teleop/driver_abi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "devices/plugin/pose_conversion.hpp"

namespace teleop::devices {

PluginHapticDevice::PluginHapticDevice(const PluginConfig& config, const std::string& config_file, double rate_hz,
                                       double stale_timeout_s)
    : driver_("haptic device 'plugin'", "haptic", config, config_file), stale_timeout_s_(stale_timeout_s) {
  const auto create = driver_.library.symbol<decltype(teleop_haptic_create)>("teleop_haptic_create");
  teleop_haptic_info info{1};
  char error[512] = "";
  driver_.create([&] { return create(config.config_yaml.c_str(), rate_hz, &info, error, sizeof error); }, error,
                 sizeof error);
  renders_force_ = info.renders_force != 0;
}

PluginHapticDevice::~PluginHapticDevice() = default;

bool PluginHapticDevice::stale(double t, const teleop_haptic_reading& in) {
  std::array<double, 19> now;
  std::copy(in.p_MH, in.p_MH + 3, now.begin());
  std::copy(in.q_MH, in.q_MH + 4, now.begin() + 3);
  std::copy(in.V_H, in.V_H + 6, now.begin() + 7);
  std::copy(in.tau_H, in.tau_H + 6, now.begin() + 13);
  if (!have_last_ || std::memcmp(now.data(), last_.data(), sizeof now) != 0) changed_t_ = t;
  last_ = now;
  have_last_ = true;
  const bool at_rest = in.p_MH[0] == 0 && in.p_MH[1] == 0 && in.p_MH[2] == 0 && std::abs(in.q_MH[0]) == 1.0;
  return stale_timeout_s_ > 0 && !at_rest && t - changed_t_ > stale_timeout_s_;
}

HandleReading PluginHapticDevice::read(double t) {
  teleop_haptic_reading in{};
  in.q_MH[0] = 1.0;
  in.ok = 1;
  const bool called = driver_.read(t, &in);
  HandleReading r;
  const bool pose_ok = to_pose(in.p_MH, in.q_MH, r.X_MH);
  r.V_H = to_vec6(in.V_H);
  r.tau_H = to_vec6(in.tau_H);
  const bool frozen = called && stale(t, in);
  if (frozen) ++stale_readings_;
  r.ok = called && !driver_.calls.faulted() && in.ok != 0 && pose_ok && r.V_H.allFinite() && r.tau_H.allFinite() &&
         !driver_.calls.last_write_failed() && !frozen;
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
  DeviceReport r{"plugin:" + driver_.library.path(), renders_force_, driver_.calls.figures(), faults_};
  r.figures.emplace_back("stale_readings", static_cast<double>(stale_readings_));
  return r;
}

std::unique_ptr<HapticDevice> make_plugin_haptic(const config::Map& device, const std::optional<config::Map>& own,
                                                 const BackendContext& ctx) {
  PluginConfig config = load_plugin_config(device, own);
  double stale_timeout_s = kDefaultStaleTimeoutS;
  config::read(*own, config, [&](auto& v, PluginConfig& c) { plugin_haptic_fields(v, c, stale_timeout_s); });
  return std::make_unique<PluginHapticDevice>(config, device.display_name(), ctx.rate_hz, stale_timeout_s);
}

std::vector<config::FieldDoc> plugin_haptic_keys(const std::string& prefix) {
  PluginConfig c;
  double stale_timeout_s = kDefaultStaleTimeoutS;
  auto rows = config::document(prefix, [&](auto& v) { plugin_haptic_fields(v, c, stale_timeout_s); });
  rows.push_back({prefix + kDriverConfigKey, "section", "", "", "", "the driver's own config, passed through as YAML text"});
  return rows;
}

}  // namespace teleop::devices
