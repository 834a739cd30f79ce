#pragma once
// `haptic.backend: plugin`: a haptic device driver loaded from a shared library through the C
// ABI of <teleop/driver_abi.h> (the contract -- threads, budget, errors, frames -- is there and
// in docs/devices.md).
//
// Staleness: a driver whose hardware thread stopped may keep returning its last reading with
// ok = 1. The host treats a reading that commands motion (X_MH not the identity) and has not
// changed at all (pose, twist, wrench bit for bit) for `stale_timeout_s` as not ok (counted
// in the figure `stale_readings`); it is ok again as soon as it changes. 0 disables the rule
// (a driver whose readings legitimately repeat while deflected must then set ok = 0 itself).

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "devices/haptic_device.hpp"
#include "devices/plugin/driver_library.hpp"
#include "devices/registry.hpp"

struct teleop_haptic_reading;

namespace teleop::devices {

inline constexpr double kDefaultStaleTimeoutS = 0.1;  // [s]

// `haptic.plugin`: the plugin keys (driver_library.hpp) and the haptic side's own.
template <class V>
void plugin_haptic_fields(V& v, PluginConfig& c, double& stale_timeout_s) {
  fields(v, c);
  v("stale_timeout_s", stale_timeout_s, "s", config::rule::non_negative(),
    "a reading older than this is not ok (hold)");
}
std::vector<config::FieldDoc> plugin_haptic_keys(const std::string& prefix);

class PluginHapticDevice final : public HapticDevice {
 public:
  // Loads the plugin and calls its create(); throws DeviceError naming the device, the config
  // file, the plugin file and the cause.
  PluginHapticDevice(const PluginConfig& config, const std::string& config_file, double rate_hz,
                     double stale_timeout_s = 0.1);
  ~PluginHapticDevice() override;

  HandleReading read(double t) override;
  void write(double t, const Wrench& tau_fb_M) override;
  DeviceButton button(double t) override;
  DeviceReport report() const override;

 private:
  PluginDriver<teleop_haptic_reading, double> driver_;
  bool renders_force_ = true;
  DeviceButton button_ = DeviceButton::kNone;
  // A deflected reading unchanged since `changed_t_` for longer than this is stale [s].
  bool stale(double t, const teleop_haptic_reading& in);
  double stale_timeout_s_;
  std::array<double, 19> last_{};  // p_MH, q_MH, V_H, tau_H of the previous reading
  double changed_t_ = 0.0;
  bool have_last_ = false;
  std::uint64_t faults_ = 0, stale_readings_ = 0;
};

std::unique_ptr<HapticDevice> make_plugin_haptic(const config::Map& device, const std::optional<config::Map>& own,
                                                 const BackendContext& ctx);

}  // namespace teleop::devices
