#pragma once
// What both services share: the command line, the sections every config has (dds,
// realtime, the run), signal handling and the exit codes.
//
//   teleop-station --config deploy/config/station.yaml [--config overlay.yaml ...] [--vendor V]
//                  [--domain N] [--vehicle-id N] [--scenario FILE] [--duration S]
//                  [--log FILE.mcap] [--summary FILE.yaml] [--ready FILE.yaml]
//   teleop-vehicle ... the same, with --world FILE instead of --scenario FILE
//
// Each side accepts only its own options (`--world` on the station is an error).
// Exit codes: 0 ok, 2 bad config or arguments, 1 runtime failure.

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "config/dds_config.hpp"
#include "config/yaml_map.hpp"
#include "live/live_config.hpp"
#include "log/recorder.hpp"
#include "runtime/realtime_loop.hpp"
#include "transport/transport.hpp"

namespace teleop::service {

constexpr int kExitOk = 0;
constexpr int kExitRuntimeFailure = 1;
constexpr int kExitBadConfig = 2;

struct CommandLine {
  std::vector<std::string> config_paths;  // base first, then overlays (later ones win)
  std::optional<std::string> vendor;
  std::optional<std::uint32_t> domain;
  std::optional<std::uint32_t> vehicle_id;
  std::optional<std::string> scenario;  // simulated haptic backend
  std::optional<std::string> world;     // simulated platform backend
  std::optional<double> duration_s;
  std::optional<std::string> log;
  std::optional<std::string> summary;   // where the exit summary goes as YAML
  std::optional<std::string> ready;     // the ready signal: streams matched (ready_file.hpp)
  bool help = false;
};

// Which executable's command line: the station takes --scenario, the vehicle --world.
enum class Side { kStation, kVehicle };
// "teleop-station" / "teleop-vehicle"; throws std::invalid_argument for any other name.
Side side_of(const std::string& program);

// Parses `side`'s command line (CLI11). `--help` sets `help` (nothing else is checked then);
// throws std::invalid_argument naming the bad option (unknown, the other side's, no value,
// not a number, out of range, no --config).
CommandLine parse_command_line(Side side, int argc, const char* const* argv);
// The generated --help text of `side`'s executable; `what` is its one-paragraph description.
std::string usage(Side side, const std::string& what);

// The run: which vehicle, how long, where the log goes.
struct RunConfig {
  std::uint32_t vehicle_id = 1;
  double duration_s = 0.0;  // 0 = until the device is finished, or SIGINT/SIGTERM
  std::string log;          // MCAP path, "" = no recording
};

// The three streams' QoS, `dds.qos.{reference,feedback,state}` (both sides read all three).
struct StreamQos {
  transport::Qos reference = transport::high_rate_qos();
  transport::Qos feedback = transport::high_rate_qos();
  transport::Qos state = transport::state_qos();
};

// Each stream's QoS with its key under `dds.qos` (the loader and the key reference read
// these names from here).
template <class Q, class F>
void for_each_stream(Q& q, F&& f) {
  f("reference", q.reference);
  f("feedback", q.feedback);
  f("state", q.state);
}

// Common sections, loaded strictly from the root map; CLI overrides applied after.
struct CommonConfig {
  RunConfig run;
  transport::ParticipantConfig dds;
  StreamQos qos;
  runtime::RealtimeConfig realtime;
  live::LiveConfig live;  // telemetry.live: {enabled, bind, port, rate_hz}
  log::RecorderOptions record;  // telemetry.record: {compression, chunk_size, flush_interval_ms}
};

// The layered config of the command line: Map::load_files(cli.config_paths).
config::Map load_layers(const CommandLine& cli);

// `dds` (required): the participant and the three streams' QoS; --domain and --vendor applied.
void load_dds(const config::Map& root, const CommandLine& cli, CommonConfig& c);
// --vehicle-id, --duration and --log over what the config says.
void apply_command_line(const CommandLine& cli, CommonConfig& c);
// The sections every service reads (common_fields.hpp) with the command line applied;
// `section` is "station" or "vehicle": the run keys live there.
CommonConfig load_common(const config::Map& root, const std::string& section,
                         const CommandLine& cli);
// `telemetry.live` (optional section; absent = off). Fails naming the key on a bad value.
live::LiveConfig load_live(const config::Map& root);
// `telemetry.record` (optional section; absent = the recorder's defaults, docs/logging.md).
log::RecorderOptions load_record(const config::Map& root);
transport::Qos load_stream_qos(const config::Map& dds, const std::string& stream,
                               const transport::Qos& defaults);

// SIGINT/SIGTERM set this flag; nothing else happens in the handler.
void install_stop_handler();
bool stop_requested();

}  // namespace teleop::service
