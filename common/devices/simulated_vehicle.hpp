#pragma once
// The simulated vehicle platform: OMAV plant (eq. 3 ideal, or rigid body under the vehicle
// core's wrench), a planar wall with friction at the tip of the 0.6 m rod, and a noisy F/T
// sensor whose reading is moved to the CoM (eq. 12), behind the VehiclePlatform interface a
// flight-controller bridge would implement.

#include <optional>

#include "devices/vehicle_platform.hpp"
#include "sim/contact.hpp"
#include "sim/ft_sensor.hpp"
#include "sim/omav.hpp"

namespace teleop::devices {

struct SimulatedVehicleConfig {
  sim::OmavParams omav;
  sim::OmavState initial;
  std::optional<sim::WallParams> wall;  // none: free flight
  sim::ToolParams tool;
  sim::FtSensorParams ft;
  double contact_threshold_N = 1.0;  // |f| at the CoM above which in_contact is reported
};

class SimulatedVehicle final : public VehiclePlatform {
 public:
  explicit SimulatedVehicle(SimulatedVehicleConfig config);

  PlatformReading read(double t) override;
  void write(double t, const PlatformCommand& command) override;
  std::optional<PlatformTruth> truth() const override {
    return PlatformTruth{contact_.in_contact, contact_.tau_ext_S, contact_.f_tip_W};
  }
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

}  // namespace teleop::devices
