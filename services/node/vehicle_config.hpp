#pragma once
// deploy/config/vehicle.yaml -> plain structs. Every key, its default, unit and rule is in
// one parameter list (vehicle_fields.hpp, common_fields.hpp, the devices' lists), listed in
// docs/config.md (generated: teleop-config-reference).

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
