#pragma once
// deploy/config/station.yaml -> plain structs. Every key, its default, unit and rule is in
// one parameter list (station_fields.hpp, common_fields.hpp, the devices' lists), listed in
// docs/config.md (generated: teleop-config-reference).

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
