// The vehicle side's registry: only platform backends (see registry.cpp).
#include "devices/mujoco/mujoco_fields.hpp"
#include "devices/registry.hpp"
#include "devices/registry_select.hpp"
#include "devices/simulated_fields.hpp"
// Real devices.
#include "devices/plugin/plugin_platform.hpp"

namespace teleop::devices {

const std::vector<PlatformBackend>& platform_backends() {
  static const std::vector<PlatformBackend> backends = {
      {"simulated", "an OMAV plant in a world with a wall and an F/T sensor", make_simulated_platform,
       simulated_platform_keys},
      {"mujoco", "the tiltrotor OMAV in MuJoCo: allocation, rotors, servos, estimator, any structure", make_mujoco_platform,
       mujoco_keys},
      // Real devices.
      {"plugin", "a flight-controller bridge plugin (.so) through <teleop/driver_abi.h>", make_plugin_platform,
       plugin_keys},
  };
  return backends;
}

std::unique_ptr<VehiclePlatform> make_platform(const config::Map& section, const BackendContext& ctx) {
  return detail::make(platform_backends(), section, ctx);
}

std::vector<config::FieldDoc> platform_keys() { return detail::keys(platform_backends(), kPlatformSection); }

}  // namespace teleop::devices
