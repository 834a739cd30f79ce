// teleop-vehicle: the aerial robot's companion computer. Tracks the station's references with
// the impedance controller (eq. 3-7), measures the contact wrench at the tool and sends it
// back (eq. 12) with an echo of the last reference for in-band round-trip measurement, plus
// the vehicle state at a lower rate. Holds its pose when references stop.
//
//   teleop-vehicle --config deploy/config/vehicle.yaml [--config overlay.yaml] [--vendor V] ...
#include <cstdio>

#include "realtime_host.hpp"
#include "service_main.hpp"

using namespace teleop;

namespace {

const char* kWhat =
    "The vehicle service: impedance control + platform (platform.backend: a simulated OMAV in its\n"
    "world, or a flight-controller bridge). Starts in hold, tracks the station's Reference once\n"
    "armed, holds within 100 ms of the last valid one.";

int run(const config::Map& root, const service::CommandLine& cli) {
  service::VehicleSetup setup = service::load_vehicle(root, cli);
  const service::VehicleConfig& cfg = setup.config;
  service::VehicleDds dds(cfg);
  service::VehicleNode node(cfg, std::move(setup.platform), dds.ports());
  std::printf("vehicle: vehicle %u, %s domain %u, platform %s, %s\n", cfg.common.run.vehicle_id,
              transport::to_string(cfg.common.dds.vendor).c_str(), cfg.common.dds.domain_id,
              node.platform().report().backend.c_str(),
              node.recording_status().empty() ? "recording off" : node.recording_status().c_str());
  std::fflush(stdout);
  const double t0 = runtime::monotonic_ns() * 1e-9;
  const service::LoopSummary loop = service::run_realtime(node, dds.publisher());
  service::VehicleSummary summary = node.summary(loop, runtime::monotonic_ns() * 1e-9 - t0);
  summary.security = dds.security();
  service::print(stdout, summary);
  if (cli.summary) service::write_yaml(*cli.summary, summary);
  return service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return service::service_main(argc, argv, "teleop-vehicle", kWhat, run); }
