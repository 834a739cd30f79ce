#pragma once
// The simulated station device: a scenario-driven operator (eq. 1) holding an admittance-
// controlled haptic arm (eq. 2), behind the same HapticDevice interface a real driver has.
// The operator starts the scenario when the station reports it is armed (as a person would
// wait for the vehicle to be live), and presses "arm" by itself while disarmed if
// auto_arm is set.

#include <optional>

#include "devices/haptic_device.hpp"
#include "sim/haptic_arm.hpp"
#include "sim/operator.hpp"
#include "sim/scenario.hpp"

namespace teleop::devices {

struct SimulatedHapticConfig {
  sim::AdmittanceParams admittance;
  sim::OperatorParams human = sim::paper_like_operator();
  bool auto_arm = true;
  double arm_retry_s = 0.5;  // press "arm" at most this often while disarmed [s]
};

class SimulatedHapticDevice final : public HapticDevice {
 public:
  SimulatedHapticDevice(SimulatedHapticConfig config, sim::Scenario scenario);

  HandleReading read(double t) override;
  void write(double t, const Wrench& tau_fb_M) override;
  DeviceButton button(double t) override;
  int intended_axis(double t) const override;
  DeviceReport report() const override { return {"simulated", true, {}, 0}; }

  // The station tells the device (its status light) whether it is armed: the operator's
  // scenario clock starts at the first arming.
  void notify_armed(double t, bool armed);
  // Scenario time [s] at station time t (negative before the first arming).
  double scenario_time(double t) const;
  bool scenario_done(double t) const;

 private:
  SimulatedHapticConfig config_;
  sim::SimulatedOperator operator_;
  sim::HapticArm arm_;
  std::optional<double> scenario_start_t_;
  bool armed_ = false;
  double last_arm_press_t_ = -1e9;
  double last_write_t_ = 0.0;
  bool has_last_write_ = false;
  Wrench tau_act_ = Wrench::Zero();
};

}  // namespace teleop::devices
