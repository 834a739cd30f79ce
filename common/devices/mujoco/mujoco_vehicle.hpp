#pragma once
// The `mujoco` platform backend: the tiltrotor OMAV simulated by MuJoCo (2.2.2, Debian
// libmujoco-dev) against any structure, behind the VehiclePlatform interface. The chain is
// the real vehicle's: the vehicle core's wrench -> tiltrotor allocation (gravity compensation,
// saturation) -> tilt servo references (slew limited) and 12 rotor thrusts (first-order lag)
// -> MuJoCo; the reading is a state estimate (IMU propagation + delayed, noisy 100 Hz pose)
// and a noisy F/T sensor at the rod mount (the wall's wrench on the tool, tool weight
// removed), moved to the CoM (eq. 12). Every realism part is a switch (docs/mujoco.md).
//
//   platform:
//     backend: mujoco
//     mujoco:
//       vehicle_model: deploy/mujoco/omav.xml     # the vehicle (names listed in that file)
//       structure: deploy/mujoco/whiteboard.xml   # any MJCF geoms (with their friction)
//       start: {p_W: [0, 0, 1.5], q_WS: [1, 0, 0, 0]}
//       tip: {stiffness_N_per_m: 2000, damping_Ns_per_m: 30}   # the tip joint = contact k, c
//       motor: {lag: true, time_constant_s: 0.0125, thrust_max_N: 20.8}   # per rotor
//       servo: {slew_limit: true, slew_rate_radps: 6, torque_max_Nm: 1.4}
//       estimator: {enabled: true, pose_rate_hz: 100, pose_latency_s: 0.005,
//                   pose_noise_m: 0.0005, pose_noise_rad: 0.002,
//                   gyro_noise_radps: 0.003, accel_noise_mps2: 0.03}
//       ft_sensor: {noise_force_N: 0.05, noise_torque_Nm: 0.005}
//       seed: 2
//       contact_threshold_N: 1.0
//
// The backend writes a top-level model (two <include>s) into a private temporary directory
// and loads it, so a user's structure never copies the vehicle. Errors: a missing or
// malformed file -> DeviceError naming the file and MuJoCo's message; a model without a name
// listed above -> DeviceError naming it. A non-finite simulation state (or MuJoCo resetting
// one) is a platform fault: the reading is not ok (the core holds), counted.

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "devices/registry.hpp"
#include "vehicle/pose_estimator.hpp"
#include "vehicle/tiltrotor_allocation.hpp"

namespace teleop::devices {

struct MujocoVehicleConfig {
  std::string vehicle_model;
  std::string structure;
  math::SE3 start;  // X_WS at t = 0 [m]
  double tip_stiffness_N_per_m = 2000.0;
  double tip_damping_Ns_per_m = 30.0;
  bool motor_lag = true;
  double motor_time_constant_s = 0.0125;
  double thrust_max_N = 20.8;  // per rotor
  bool servo_slew_limit = true;
  double servo_slew_radps = 6.0;
  double servo_torque_max_Nm = 1.4;
  bool estimator = true;
  double pose_rate_hz = 100.0;
  double pose_latency_s = 0.005;
  double pose_noise_m = 0.0005;
  double pose_noise_rad = 0.002;
  double gyro_noise_radps = 0.003;
  double accel_noise_mps2 = 0.03;
  double ft_noise_force_N = 0.05;
  double ft_noise_torque_Nm = 0.005;
  std::uint64_t seed = 2;
  double contact_threshold_N = 1.0;
};

// What the backend counts (also in its DeviceReport figures).
struct MujocoCounters {
  std::uint64_t steps = 0;
  std::uint64_t allocation_saturated = 0;  // write()s whose wrench the rotors could not render
  std::uint64_t servo_slew_limited = 0;    // write()s with a tilt reference rate-limited
  std::uint64_t sim_faults = 0;            // non-finite or reset simulation states
  std::uint64_t pose_updates = 0;          // pose measurements fused
};

class MujocoVehicle final : public VehiclePlatform {
 public:
  explicit MujocoVehicle(const MujocoVehicleConfig& config);
  ~MujocoVehicle() override;

  PlatformReading read(double t) override;
  void write(double t, const PlatformCommand& command) override;
  std::optional<PlatformTruth> truth() const override;
  std::optional<PlatformScene> scene() const override;
  std::optional<PlatformActuators> actuators() const override;
  DeviceReport report() const override;

  const MujocoCounters& counters() const { return counters_; }
  // Ground truth of the free body: X_WS [m], v_W [m/s], w_S [rad/s].
  math::SE3 true_pose() const;
  math::Vec3 true_v_W() const;
  math::Vec3 true_w_S() const;
  const vehicle::TiltrotorCommand& last_command() const { return command_; }
  // The simulated arm tilts [rad] and each arm's rotor thrust (lagged states, both rotors) [N].
  std::array<double, vehicle::kTiltArms> tilt_angles_rad() const;
  std::array<double, vehicle::kTiltArms> arm_thrusts_N() const;
  double mass_kg() const { return mass_kg_; }
  math::Vec3 inertia_diag_kgm2() const;  // composite inertia at the CoM, in S [kg m^2]
  // The structure's geoms (every geom not on the vehicle) as shapes in W, at their poses now.
  std::vector<WorldShape> structure_shapes() const;

 private:
 public:
  struct Sim;  // the MuJoCo model, data and the indices of the names it needs

 private:
  void reset_to_start();
  void step_once();
  void apply_tip_friction();
  void update_tip_friction();
  void apply_servo_and_rotors();
  void measure_pose();
  bool state_finite() const;
  math::Wrench ft_reading_S(const math::Mat3& R_WS);

  MujocoVehicleConfig config_;
  std::unique_ptr<Sim> sim_;
  vehicle::TiltrotorAllocation allocation_;
  vehicle::PoseEstimator estimator_;
  vehicle::TiltrotorCommand command_;
  std::array<double, vehicle::kTiltArms> tilt_ref_{};
  MujocoCounters counters_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double mass_kg_ = 0.0;
  double last_write_t_ = 0.0;
  bool has_last_write_ = false;
  bool fault_ = false;
  std::uint64_t pose_every_ = 10;
  std::uint64_t latency_steps_ = 5;
};

// Reads platform.mujoco (strict). Throws config::ConfigError.
MujocoVehicleConfig read_mujoco_config(const config::Map& device, const std::optional<config::Map>& own);

// The `mujoco` platform backend (devices/registry.hpp).
std::unique_ptr<VehiclePlatform> make_mujoco_platform(const config::Map& device, const std::optional<config::Map>& own,
                                                      const BackendContext& ctx);

}  // namespace teleop::devices
