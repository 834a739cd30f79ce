// The haptic backends (the station side; the platforms are in platform_registry.cpp), so
// with --as-needed (services/) the vehicle binary links none of
// their libraries (libspnav) and the station none of the platforms' (MuJoCo).
#include "devices/registry.hpp"
#include "devices/registry_select.hpp"
#include "devices/simulated_fields.hpp"
// Real devices.
#include "devices/plugin/plugin_haptic_device.hpp"
#include "devices/spacenav/spacenav_device.hpp"

namespace teleop::devices {

const std::vector<HapticBackend>& haptic_backends() {
  static const std::vector<HapticBackend> backends = {
      {"simulated", "a scenario-driven operator holding an admittance-controlled arm", make_simulated_haptic,
       simulated_haptic_keys},
      // Real devices.
      {"spacenav", "a 3Dconnexion SpaceMouse through spacenavd (libspnav); renders no force", make_spacenav,
       spacenav_keys},
      {"plugin", "a driver plugin (.so) through <teleop/driver_abi.h>", make_plugin_haptic,
       plugin_haptic_keys},
  };
  return backends;
}

std::unique_ptr<HapticDevice> make_haptic(const config::Map& section, const BackendContext& ctx) {
  auto device = detail::make(haptic_backends(), section, ctx);
  // The admittance a device renders (eq. 2) is the device's, whatever drives it; the simulated
  // arm renders it, a real device's own section configures its driver.
  section.ignore(sim::kAdmittanceSection[1]);
  return device;
}

std::vector<config::FieldDoc> haptic_keys() {
  auto rows = detail::keys(haptic_backends(), kHapticSection);
  sim::AdmittanceParams a;
  for (auto& r : config::document(std::string(kHapticSection) + ".", [&](auto& v) { admittance_section(v, a); }))
    rows.push_back(r);
  return rows;
}

}  // namespace teleop::devices
