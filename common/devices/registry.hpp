#pragma once
// Device backends by name: `haptic.backend` (station) and `platform.backend` (vehicle) pick
// one of the registered factories; a name that is not registered is a config error listing
// the ones that are. A backend reads its own keys from its section (strictly, through
// config::Map) and may refuse to start (DeviceError: the device, the file and the cause).
//
//   haptic:
//     backend: simulated            # simulated | spacenav | plugin
//     simulated: {...}              # each backend's keys live under its own name
//     spacenav: {...}
//     plugin: {path: driver.so, call_budget_us: 200, config: {...}}
//
// Sections of the backends that are not selected are allowed (a base file may document
// them; an overlay switches the backend) and not read. Relative paths in a section resolve
// against the working directory.

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/fields.hpp"
#include "config/yaml_map.hpp"
#include "control/impedance.hpp"
#include "sim/haptic_arm_fields.hpp"
#include "devices/haptic_device.hpp"
#include "devices/vehicle_platform.hpp"

namespace teleop::devices {

// A device that cannot start or failed hard: names the device, the file and the cause.
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a backend may need besides its own section.
struct BackendContext {
  double rate_hz = 1000.0;               // the loop rate read()/write() are called at [Hz]
  std::optional<std::string> scenario;   // --scenario override (simulated haptic backend only)
  std::optional<std::string> world;      // --world override (simulated platform backend only)
  // Vehicle side: the impedance the controller renders and its plant model; the simulated
  // platform's ideal-impedance plant renders exactly this, and its rigid body has this mass.
  control::ImpedanceParams vehicle_impedance;
};

template <class Device>
struct Backend {
  std::string name;
  std::string what;  // one line for --help and error messages
  // `backend_section` is `<haptic|platform>.<name>` (absent if the file has none); `device`
  // the whole `haptic` / `platform` section.
  std::function<std::unique_ptr<Device>(const config::Map& device, const std::optional<config::Map>& backend_section,
                                        const BackendContext& ctx)>
      make;
  // The keys of `<haptic|platform>.<name>` with their defaults (docs/config.md).
  std::function<std::vector<config::FieldDoc>(const std::string& prefix)> keys;
};
using HapticBackend = Backend<HapticDevice>;
using PlatformBackend = Backend<VehiclePlatform>;

// The top-level sections the registries read.
inline constexpr const char* kHapticSection = sim::kAdmittanceSection[0];
inline constexpr const char* kPlatformSection = "platform";

const std::vector<HapticBackend>& haptic_backends();
const std::vector<PlatformBackend>& platform_backends();

// Reads `backend` from `section` (default "simulated"), builds that backend. Throws
// config::ConfigError for an unknown name or a bad key, DeviceError if the device refuses.
std::unique_ptr<HapticDevice> make_haptic(const config::Map& section, const BackendContext& ctx);
// Every key of the `haptic` / `platform` section, each backend's under its name.
std::vector<config::FieldDoc> haptic_keys();
std::vector<config::FieldDoc> platform_keys();
std::unique_ptr<VehiclePlatform> make_platform(const config::Map& section, const BackendContext& ctx);

}  // namespace teleop::devices
