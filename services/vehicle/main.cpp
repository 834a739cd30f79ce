// teleop-vehicle: the aerial robot's companion computer. Tracks the station's references with
// the impedance controller (eq. 3-7), measures the contact wrench at the tool and sends it
// back (eq. 12) with an echo of the last reference for in-band round-trip measurement, plus
// the vehicle state at a lower rate. Holds its pose when references stop.
//
//   teleop-vehicle --config deploy/config/vehicle.yaml [--config overlay.yaml] [--vendor V] ...
#include <string>

#include "realtime_host.hpp"
#include "service_main.hpp"

using namespace teleop;

namespace {

const char* kWhat =
    "The vehicle service: impedance control + platform (platform.backend: a simulated OMAV in its\n"
    "world, or a flight-controller bridge). Starts in hold, tracks the station's Reference once\n"
    "armed, holds within 100 ms of the last valid one.";

std::string banner(const service::VehicleNode& node) {
  const auto& c = node.config().common;
  return "vehicle: vehicle " + std::to_string(c.run.vehicle_id) + ", " + transport::to_string(c.dds.vendor) +
         " domain " + std::to_string(c.dds.domain_id) + ", platform " + node.platform().report().backend;
}

int run(const config::Map& root, const service::CommandLine& cli) {
  service::VehicleSetup setup = service::load_vehicle(root, cli);
  return service::run_service<service::VehicleDds, service::VehicleNode>(setup.config, std::move(setup.platform), cli,
                                                                        banner);
}

}  // namespace

int main(int argc, char** argv) { return service::service_main(argc, argv, "teleop-vehicle", kWhat, run); }
