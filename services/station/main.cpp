// teleop-station: the operator's machine. Reads the haptic device, generates SE(3) rate-
// control references (eq. 8-9) for the vehicle over DDS, renders recentering + interaction
// feedback (eq. 10-12) from the vehicle's Feedback, and records the session.
//
//   teleop-station --config deploy/config/station.yaml [--config overlay.yaml] [--vendor V] ...
#include <cstdio>

#include "realtime_host.hpp"
#include "service_main.hpp"

using namespace teleop;

namespace {

const char* kWhat =
    "The station service: operator + haptic device (haptic.backend). Sends Reference at the loop\n"
    "rate, renders the vehicle's Feedback, arms once the vehicle's state is known, records to MCAP.";

int run(const config::Map& root, const service::CommandLine& cli) {
  service::StationSetup setup = service::load_station(root, cli);
  const service::StationConfig& cfg = setup.config;
  service::StationDds dds(cfg);
  service::StationNode node(cfg, std::move(setup.device), dds.ports());
  const auto& d = node.device().report();
  std::printf("station: vehicle %u, %s domain %u, device %s%s, %s\n", cfg.common.run.vehicle_id,
              transport::to_string(cfg.common.dds.vendor).c_str(), cfg.common.dds.domain_id, d.backend.c_str(),
              d.renders_force ? "" : " (renders no force: unilateral, no interaction feedback)",
              node.recording_status().empty() ? "recording off" : node.recording_status().c_str());
  std::fflush(stdout);
  const double t0 = runtime::monotonic_ns() * 1e-9;
  const service::LoopSummary loop = service::run_realtime(node, dds.publisher());
  service::StationSummary summary = node.summary(loop, runtime::monotonic_ns() * 1e-9 - t0);
  summary.security = dds.security();
  service::print(stdout, summary);
  if (cli.summary) service::write_yaml(*cli.summary, summary);
  return service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) { return service::service_main(argc, argv, "teleop-station", kWhat, run); }
