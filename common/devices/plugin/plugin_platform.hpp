#pragma once
// `platform.backend: plugin`: a flight-controller bridge loaded from a shared library through
// the C ABI of <teleop/driver_abi.h> (the contract is there and in docs/devices.md).

#include <memory>
#include <optional>
#include <string>

#include "devices/plugin/driver_library.hpp"
#include "devices/registry.hpp"
#include "devices/vehicle_platform.hpp"

struct teleop_platform_reading;
struct teleop_platform_command;

namespace teleop::devices {

class PluginPlatform final : public VehiclePlatform {
 public:
  PluginPlatform(const PluginConfig& config, const std::string& config_file, double rate_hz);
  ~PluginPlatform() override;

  PlatformReading read(double t) override;
  void write(double t, const PlatformCommand& command) override;
  DeviceReport report() const override;

 private:
  PluginDriver<teleop_platform_reading, teleop_platform_command> driver_;
  std::uint64_t faults_ = 0;
};

std::unique_ptr<VehiclePlatform> make_plugin_platform(const config::Map& device,
                                                      const std::optional<config::Map>& own,
                                                      const BackendContext& ctx);

}  // namespace teleop::devices
