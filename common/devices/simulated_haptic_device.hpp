#pragma once
// The simulated station device: a scenario-driven operator (eq. 1) holding an admittance-
// controlled haptic arm (eq. 2), behind the same HapticDevice interface a real driver has.
// The operator starts the scenario when the station reports it is armed (as a person would
// wait for the vehicle to be live), presses "arm" by itself while disarmed if auto_arm is
// set, and lets go of the handle for `linger_s` after the script before the device reports
// finished.
//
//   haptic:
//     backend: simulated
//     admittance: {M: [...6], D: [...6]}      # eq. (2), rendered by the arm
//     simulated:
//       scenario: deploy/scenarios/push_and_slide.yaml   # or an inline mapping (--scenario overrides)
//       trials: 5                                        # optional: repeat the script
//       operator: {model: paper_like, seed: 1}           # paper_like | perfect
//       auto_arm: true

#include <optional>

#include "devices/registry.hpp"
#include "sim/haptic_arm.hpp"
#include "sim/operator.hpp"
#include "sim/scenario.hpp"

namespace teleop::devices {

struct SimulatedHapticConfig {
  sim::AdmittanceParams admittance;
  sim::OperatorParams human = sim::paper_like_operator();
  bool auto_arm = true;
  double arm_retry_s = 0.5;  // press "arm" at most this often while disarmed [s]
  double linger_s = 1.0;     // hands off after the script, before finished() [s]
};

class SimulatedHapticDevice final : public HapticDevice {
 public:
  SimulatedHapticDevice(SimulatedHapticConfig config, sim::Scenario scenario);

  HandleReading read(double t) override;
  void write(double t, const Wrench& tau_fb_M) override;
  DeviceButton button(double t) override;
  int intended_axis(double t) const override;
  // The operator's scenario clock starts at the first arming.
  void on_armed(double t, bool armed) override;
  bool finished(double t) const override;
  DeviceReport report() const override { return {"simulated", true, {}, 0}; }

  // Scenario time [s] at station time t (negative before the first arming).
  double scenario_time(double t) const;

 private:
  bool scenario_done(double t) const;
  SimulatedHapticConfig config_;
  sim::SimulatedOperator operator_;
  sim::HapticArm arm_;
  std::optional<double> scenario_start_t_;
  bool armed_ = false;
  double last_arm_press_t_ = -1e9;
  double last_write_t_ = 0.0;
  bool has_last_write_ = false;
  Wrench tau_act_ = Wrench::Zero();
  // The human wrench over the last write's interval: the sub-steps' wrenches weighted by
  // their length (what acted over the interval, not the last sub-step's instant) [N; N m].
  Wrench tau_H_interval_ = Wrench::Zero();
};

// The `simulated` haptic backend (devices/registry.hpp).
std::unique_ptr<HapticDevice> make_simulated_haptic(const config::Map& device, const std::optional<config::Map>& own,
                                                    const BackendContext& ctx);

}  // namespace teleop::devices
