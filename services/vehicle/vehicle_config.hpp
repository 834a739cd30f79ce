#pragma once
// deploy/config/vehicle.yaml -> plain structs. Keys (all strict, see README):
//   vehicle:    vehicle_id, duration_s, scenario (world: wall + initial pose), log,
//               state_rate_hz, reference_timeout_s, extrapolate_reference,
//               impedance.{M[6], D[6], K[6]},  (eq. 3, rendered; identify writes these keys)
//               control.{force_limit[3], torque_limit[3], external_wrench_feedforward},
//               plant.{model (ideal_impedance | rigid_body), mass_kg, inertia[3], wrench_max[6]},
//               ft_sensor.{noise_force_N, noise_torque_Nm, seed},
//               passivity.{mode, energy_reserve_J, drift_return_rate, drift_return_speed_max,
//                          drift_return_max_wrench}
//   realtime:   rate_hz, fifo_priority, lock_memory, cpu
//   dds:        see config/dds_config.hpp; dds.qos.{reference,feedback,state}
//   validation: reference.{position_abs_max_m, linear_speed_max_mps, angular_speed_max_radps}
//   link:       impair.{feedback,vehicle_state}.{...}, release_priority (see link_config.hpp)

#include "devices/simulated_vehicle.hpp"
#include "link_config.hpp"
#include "safety/validation.hpp"
#include "service_options.hpp"
#include "vehicle/vehicle_core.hpp"

namespace teleop::service {

struct VehicleConfig {
  CommonConfig common;
  transport::Qos reference_qos = transport::high_rate_qos();
  transport::Qos feedback_qos = transport::high_rate_qos();
  transport::Qos state_qos = transport::state_qos();
  double state_rate_hz = 50.0;
  vehicle::VehicleParams core;
  devices::SimulatedVehicleConfig platform;
  safety::ReferenceLimits reference_limits;
  std::int64_t writer_handover_ns = safety::WriterSession::kDefaultHandoverNs;  // validation.writer_handover_s
  LinkConfig link;  // impairment of the outgoing feedback and vehicle_state streams
};

VehicleConfig load_vehicle_config(const CommandLine& cli);

}  // namespace teleop::service
