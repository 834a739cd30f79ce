#pragma once
// The simulated vehicle platform: OMAV plant (eq. 3 ideal, or rigid body under the vehicle
// core's wrench), a planar wall with friction at the tip of the 0.6 m rod, and a noisy F/T
// sensor whose reading is moved to the CoM (eq. 12), behind the VehiclePlatform interface a
// flight-controller bridge would implement.
//
//   platform:
//     backend: simulated
//     simulated:
//       world: deploy/worlds/whiteboard.yaml   # wall, tool, start pose (--world overrides)
//       plant: {model: ideal_impedance, wrench_max: [30, 30, 30, 5, 5, 5]}  # | rigid_body
//       ft_sensor: {noise_force_N: 0.05, noise_torque_Nm: 0.005, seed: 2}
//       contact_threshold_N: 1.0
//
// The plant's mass and inertia are the vehicle's (vehicle.model); the ideal-impedance plant
// renders exactly the impedance the controller is tuned for (vehicle.impedance).

#include <optional>

#include "devices/registry.hpp"
#include "sim/world.hpp"
#include "sim/contact.hpp"
#include "sim/ft_sensor.hpp"
#include "sim/omav.hpp"

namespace teleop::devices {

struct SimulatedVehicleConfig {
  sim::OmavParams omav;
  sim::World world;  // wall (none: free flight), tool, start pose
  sim::FtSensorParams ft;
  double contact_threshold_N = 1.0;  // |f| at the CoM above which in_contact is reported
};

class SimulatedVehicle final : public VehiclePlatform {
 public:
  explicit SimulatedVehicle(SimulatedVehicleConfig config);

  PlatformReading read(double t) override;
  void write(double t, const PlatformCommand& command) override;
  std::optional<PlatformTruth> truth() const override {
    return PlatformTruth{contact_.in_contact, contact_.wrench_ext_S, contact_.f_tip_W};
  }
  std::optional<PlatformScene> scene() const override;
  DeviceReport report() const override { return {"simulated", true, {}, 0}; }

  const sim::OmavState& state() const { return omav_.state(); }
  const sim::ContactResult& last_contact() const { return contact_; }

 private:
  SimulatedVehicleConfig config_;
  sim::Omav omav_;
  sim::FtSensor ft_;
  sim::ContactResult contact_;
  double last_write_t_ = 0.0;
  bool has_last_write_ = false;
};

// The `simulated` platform backend (devices/registry.hpp).
std::unique_ptr<VehiclePlatform> make_simulated_platform(const config::Map& device,
                                                         const std::optional<config::Map>& own,
                                                         const BackendContext& ctx);

}  // namespace teleop::devices
