#pragma once
// deploy/config/vehicle.yaml -> plain structs. Keys (all strict, see README):
//   vehicle:    vehicle_id, duration_s, log,
//               state_rate_hz, reference_timeout_s, extrapolate_reference,
//               impedance.{M[6], D[6], K[6]},  (eq. 3, rendered; identify writes these keys)
//               model.{mass_kg, inertia[3]},   (the controller's plant model)
//               control.{force_limit[3], torque_limit[3], external_wrench_feedforward},
//               passivity.{mode, energy_reserve_J, drift_return_rate, drift_return_speed_max,
//                          drift_return_max_wrench}
//   platform:   backend (devices/registry.hpp), <backend>.{...} (simulated: world, plant, ft_sensor)
//   realtime:   rate_hz, fifo_priority, lock_memory, cpu
//   dds:        see config/dds_config.hpp; dds.qos.{reference,feedback,state}
//   validation: reference.{position_abs_max_m, linear_speed_max_mps, angular_speed_max_radps}
//   link:       impair.{feedback,vehicle_state}.{...}, release_priority (see link_config.hpp)

#include <memory>

#include "devices/registry.hpp"
#include "link_config.hpp"
#include "safety/validation.hpp"
#include "service_options.hpp"
#include "vehicle/vehicle_core.hpp"

namespace teleop::service {

struct VehicleConfig {
  CommonConfig common;
  double state_rate_hz = 50.0;
  vehicle::VehicleParams core;
  safety::ReferenceLimits reference_limits;
  safety::ReceiveTiming receive_timing;  // validation.writer_handover_s; late after the watchdog timeout
  LinkConfig link;  // impairment of the outgoing feedback and vehicle_state streams
};

// A vehicle ready to run: its parameters and its platform (built by the backend registry).
struct VehicleSetup {
  VehicleConfig config;
  std::unique_ptr<devices::VehiclePlatform> platform;
};

// As load_station (station_config.hpp), for the vehicle.
VehicleSetup load_vehicle(const config::Map& root, const CommandLine& cli);

}  // namespace teleop::service
