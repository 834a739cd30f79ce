#pragma once
// The keys of `platform.mujoco` (config/fields.hpp), written once: the loader and
// docs/config.md read them from here.

#include "config/fields.hpp"
#include "devices/mujoco/mujoco_vehicle.hpp"
#include "sim/world.hpp"
#include "vehicle/pose_estimator.hpp"

namespace teleop::devices {

template <class V>
void fields(V& v, MujocoVehicleConfig& c, math::Vec4& q) {
  namespace rule = config::rule;
  v("vehicle_model", c.vehicle_model, "", rule::required(), "MJCF of the vehicle");
  v("structure", c.structure, "", rule::required(), "MJCF of the structure it touches");
  v.required_section("start", "where the vehicle starts", [&](auto& s) { sim::start_pose_fields(s, c.start, q); });
  v.section("tip", "the tool tip's contact", [&](auto& s) {
    s("stiffness_N_per_m", c.tip_stiffness_N_per_m, "N/m", rule::positive(), "contact stiffness");
    s("damping_Ns_per_m", c.tip_damping_Ns_per_m, "N s/m", rule::non_negative(), "contact damping");
  });
  v.section("motor", "the rotors", [&](auto& s) {
    s("lag", c.motor_lag, "", rule::any(), "first-order thrust lag");
    s("time_constant_s", c.motor_time_constant_s, "s", rule::in(0.001, 1.0), "of the thrust lag");
    s("thrust_max_N", c.thrust_max_N, "N", rule::positive(), "per rotor");
  });
  v.section("servo", "the arm tilt servos", [&](auto& s) {
    s("slew_limit", c.servo_slew_limit, "", rule::any(), "rate-limit the tilt reference");
    s("slew_rate_radps", c.servo_slew_radps, "rad/s", rule::positive(), "tilt rate limit");
    s("torque_max_Nm", c.servo_torque_max_Nm, "N m", rule::positive(), "servo torque limit");
  });
  v.section("estimator", "the pose estimate the controller sees", [&](auto& s) {
    s("enabled", c.estimator, "", rule::any(), "false: the true state");
    s("pose_rate_hz", c.pose_rate_hz, "Hz", rule::in(1.0, 1000.0), "pose measurement rate");
    s("pose_latency_s", c.pose_latency_s, "s", rule::in(0.0, (vehicle::PoseEstimator::kHistory - 1) * 0.001),
      "pose measurement latency");
    s("pose_noise_m", c.pose_noise_m, "m", rule::non_negative(), "position noise std dev");
    s("pose_noise_rad", c.pose_noise_rad, "rad", rule::non_negative(), "attitude noise std dev");
    s("gyro_noise_radps", c.gyro_noise_radps, "rad/s", rule::non_negative(), "gyro noise std dev");
    s("accel_noise_mps2", c.accel_noise_mps2, "m/s^2", rule::non_negative(), "accelerometer noise std dev");
  });
  v.section("ft_sensor", "the force/torque sensor", [&](auto& s) {
    s("noise_force_N", c.ft_noise_force_N, "N", rule::non_negative(), "noise std dev per axis");
    s("noise_torque_Nm", c.ft_noise_torque_Nm, "N m", rule::non_negative(), "noise std dev per axis");
  });
  v("seed", c.seed, "", rule::any(), "random seed of the noises");
  v("contact_threshold_N", c.contact_threshold_N, "N", rule::positive(), "|f| above which in_contact is reported");
}

std::vector<config::FieldDoc> mujoco_keys(const std::string& prefix);

}  // namespace teleop::devices
