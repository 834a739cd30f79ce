#pragma once
// deploy/config/station.yaml -> plain structs. Keys (all strict, see README):
//   station:    vehicle_id, duration_s, log, passivity.{mode, energy_reserve_J}
//   realtime:   rate_hz, fifo_priority, lock_memory, cpu
//   dds:        see config/dds_config.hpp; dds.qos.{reference,feedback,state}
//   rate_control: v_max, w_max, v_ref_limit[3], w_ref_limit[3], a_ref_limit[3], alpha_ref_limit[3],
//               arm_ramp_s
//   feedback:   K_rec[6], force_limit[3], torque_limit[3], recentering, interaction,
//               ramp_start_s, timeout_s (the tool is the vehicle's: VehicleState::r_ST_S)
//   haptic:     backend (devices/registry.hpp), admittance.{M[6], D[6]}, <backend>.{...}
//   decoupling: adaptive.{enabled, K_extra[6], D_extra[6]}, snap.{enabled, enter_ratio, exit_ratio},
//               lock.{enabled, initial (free|translation_only|rotation_only|x|y|z|roll|pitch|yaw)}
//   validation: feedback.{force_abs_max_N, torque_abs_max_Nm},
//               state.{position_abs_max_m, linear_speed_max_mps, angular_speed_max_radps}
//   link:       impair.reference.{...}, release_priority (see link_config.hpp)

#include <memory>

#include "devices/registry.hpp"
#include "link_config.hpp"
#include "safety/validation.hpp"
#include "service_options.hpp"
#include "station/station_core.hpp"

namespace teleop::service {

struct StationConfig {
  CommonConfig common;
  station::StationParams core;
  safety::FeedbackLimits feedback_limits;
  safety::StateLimits state_limits;
  safety::ReceiveTiming receive_timing;  // validation.writer_handover_s; late after the watchdog timeout
  LinkConfig link;  // impairment of the outgoing reference stream
};

// A station ready to run: its parameters and its device (built by the backend registry).
struct StationSetup {
  StationConfig config;
  std::unique_ptr<devices::HapticDevice> device;
};

// Reads every section strictly from `root` (a layered config), builds the device, then
// rejects unknown keys. Throws config::ConfigError with the file, key, value and rule, or
// devices::DeviceError when the device refuses to start.
StationSetup load_station(const config::Map& root, const CommandLine& cli);

}  // namespace teleop::service
