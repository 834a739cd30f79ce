#include "devices/registry.hpp"

#include "devices/simulated_haptic_device.hpp"
#include "devices/simulated_vehicle.hpp"
// Real devices (issue 14).
#include "devices/plugin/plugin_haptic_device.hpp"
#include "devices/plugin/plugin_platform.hpp"
#include "devices/spacenav/spacenav_device.hpp"
#include "devices/mujoco/mujoco_vehicle.hpp"

namespace teleop::devices {
namespace {

template <class Device>
std::vector<std::string> names(const std::vector<Backend<Device>>& backends) {
  std::vector<std::string> out;
  for (const auto& b : backends) out.push_back(b.name);
  return out;
}

template <class Device>
std::unique_ptr<Device> make(const std::vector<Backend<Device>>& backends, const config::Map& section,
                             const BackendContext& ctx) {
  const std::string name =
      config::one_of(section, "backend", section.get<std::string>("backend", "simulated"), names(backends));
  std::unique_ptr<Device> device;
  for (const auto& b : backends) {
    if (b.name == name) device = b.make(section, section.optional_child(b.name), ctx);
    else section.ignore(b.name);
  }
  return device;
}

}  // namespace

const std::vector<HapticBackend>& haptic_backends() {
  static const std::vector<HapticBackend> backends = {
      {"simulated", "a scenario-driven operator holding an admittance-controlled arm", make_simulated_haptic},
      // Real devices (issue 14).
      {"spacenav", "a 3Dconnexion SpaceMouse through spacenavd (libspnav); renders no force", make_spacenav},
      {"plugin", "a driver plugin (.so) through <teleop/driver_abi.h>", make_plugin_haptic},
  };
  return backends;
}

const std::vector<PlatformBackend>& platform_backends() {
  static const std::vector<PlatformBackend> backends = {
      {"simulated", "an OMAV plant in a world with a wall and an F/T sensor", make_simulated_platform},
      {"mujoco", "the tiltrotor OMAV in MuJoCo: allocation, rotors, servos, estimator, any structure", make_mujoco_platform},
      // Real devices (issue 14).
      {"plugin", "a flight-controller bridge plugin (.so) through <teleop/driver_abi.h>", make_plugin_platform},
  };
  return backends;
}

std::unique_ptr<HapticDevice> make_haptic(const config::Map& section, const BackendContext& ctx) {
  auto device = make(haptic_backends(), section, ctx);
  // The admittance a device renders (eq. 2) is the device's, whatever drives it; the simulated
  // arm renders it, a real device's own section configures its driver.
  section.ignore("admittance");
  return device;
}

std::unique_ptr<VehiclePlatform> make_platform(const config::Map& section, const BackendContext& ctx) {
  return make(platform_backends(), section, ctx);
}

}  // namespace teleop::devices
