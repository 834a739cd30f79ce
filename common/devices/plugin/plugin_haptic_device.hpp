#pragma once
// `haptic.backend: plugin`: a haptic device driver loaded from a shared library through the C
// ABI of <teleop/driver_abi.h> (the contract -- threads, budget, errors, frames -- is there and
// in docs/devices.md).

#include <memory>
#include <optional>
#include <string>

#include "devices/haptic_device.hpp"
#include "devices/plugin/driver_library.hpp"
#include "devices/registry.hpp"

struct teleop_haptic_reading;

namespace teleop::devices {

class PluginHapticDevice final : public HapticDevice {
 public:
  // Loads the plugin and calls its create(); throws DeviceError naming the device, the config
  // file, the plugin file and the cause.
  PluginHapticDevice(const PluginConfig& config, const std::string& config_file, double rate_hz);
  ~PluginHapticDevice() override;

  HandleReading read(double t) override;
  void write(double t, const Wrench& tau_fb_M) override;
  DeviceButton button(double t) override;
  DeviceReport report() const override;

 private:
  PluginDriver<teleop_haptic_reading, double> driver_;
  bool renders_force_ = true;
  DeviceButton button_ = DeviceButton::kNone;
  std::uint64_t faults_ = 0;
};

std::unique_ptr<HapticDevice> make_plugin_haptic(const config::Map& device, const std::optional<config::Map>& own,
                                                 const BackendContext& ctx);

}  // namespace teleop::devices
