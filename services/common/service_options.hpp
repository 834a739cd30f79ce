#pragma once
// What both services share: the command line, the sections every config has (dds,
// realtime, the run), signal handling and the exit codes.
//
//   <service> --config deploy/config/<machine>.yaml [--vendor V] [--domain N]
//             [--vehicle-id N] [--scenario FILE] [--duration S] [--log FILE.mcap]
//
// Exit codes: 0 ok, 2 bad config or arguments, 1 runtime failure.

#include <atomic>
#include <optional>
#include <string>

#include "config/dds_config.hpp"
#include "config/yaml_map.hpp"
#include "live/live_config.hpp"
#include "runtime/realtime_loop.hpp"
#include "transport/transport.hpp"

namespace teleop::service {

constexpr int kExitOk = 0;
constexpr int kExitRuntimeFailure = 1;
constexpr int kExitBadConfig = 2;

struct CommandLine {
  std::string config_path;
  std::optional<std::string> vendor;
  std::optional<std::uint32_t> domain;
  std::optional<std::uint32_t> vehicle_id;
  std::optional<std::string> scenario;
  std::optional<double> duration_s;
  std::optional<std::string> log;
  bool help = false;
};

// Throws std::invalid_argument naming the bad argument.
CommandLine parse_command_line(int argc, char** argv);
std::string usage(const std::string& program, const std::string& what);

// The run: which vehicle, how long, what scenario, where the log goes.
struct RunConfig {
  std::uint32_t vehicle_id = 1;
  double duration_s = 0.0;  // 0 = until the scenario is over, or SIGINT/SIGTERM
  std::string scenario;     // path; relative paths are resolved against the working dir
  std::string log;          // MCAP path, "" = no recording
};

// Common sections, loaded strictly from the root map; CLI overrides applied after.
struct CommonConfig {
  RunConfig run;
  transport::ParticipantConfig dds;
  runtime::RealtimeConfig realtime;
  live::LiveConfig live;  // telemetry.live: {enabled, bind, port, rate_hz}
};

// `section` is "station" or "vehicle": the run keys live there.
CommonConfig load_common(const config::Map& root, const std::string& section,
                         const CommandLine& cli);
// `telemetry.live` (optional section; absent = off). Fails naming the key on a bad value.
live::LiveConfig load_live(const config::Map& root);
transport::Qos load_stream_qos(const config::Map& dds, const std::string& stream,
                               const transport::Qos& defaults);

// "cpu=12.3 s (4.1 % of one core over 300.0 s) peak_rss=18.2 MB": the process's own
// resource use, printed in each service's exit summary.
std::string resource_summary(double wall_s);

// SIGINT/SIGTERM set this flag; nothing else happens in the handler.
void install_stop_handler();
bool stop_requested();

}  // namespace teleop::service
