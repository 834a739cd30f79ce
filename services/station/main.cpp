// teleop-station: the operator's machine. Reads the haptic device, generates SE(3) rate-
// control references (eq. 8-9) for the vehicle over DDS, renders recentering + interaction
// feedback (eq. 10-12) from the vehicle's Feedback, and records the session.
//
//   teleop-station --config deploy/config/station.yaml [--config overlay.yaml] [--vendor V] ...
#include <string>

#include "realtime_host.hpp"
#include "service_main.hpp"

using namespace teleop;

namespace {

const char* kWhat =
    "The station service: operator + haptic device (haptic.backend). Sends Reference at the loop\n"
    "rate, renders the vehicle's Feedback, arms once the vehicle echoes its references (a two-way\n"
    "link), records to MCAP.";

std::string banner(const service::StationNode& node) {
  const auto& c = node.config().common;
  const auto d = node.device().report();
  return "station: vehicle " + std::to_string(c.run.vehicle_id) + ", " + transport::to_string(c.dds.vendor) +
         " domain " + std::to_string(c.dds.domain_id) + ", device " + d.backend +
         (d.renders_force ? "" : " (renders no force: unilateral, no interaction feedback)");
}

int run(const config::Map& root, const service::CommandLine& cli) {
  service::StationSetup setup = service::load_station(root, cli);
  return service::run_service<service::StationDds, service::StationNode>(setup.config, std::move(setup.device), cli,
                                                                        banner);
}

}  // namespace

int main(int argc, char** argv) { return service::service_main(argc, argv, "teleop-station", kWhat, run); }
