#include "service_options.hpp"

#include "common_fields.hpp"

#include <arpa/inet.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace teleop::service {
namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

void install_stop_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_stop.load(); }

namespace {

const char* program_of(Side side) { return side == Side::kStation ? "teleop-station" : "teleop-vehicle"; }
// The option only the other side takes.
const char* other_option(Side side) { return side == Side::kStation ? "--world" : "--scenario"; }

// The options as CLI11 fills them; `CommandLine`'s optionals are set from the ones given.
struct Given {
  std::vector<std::string> configs;
  std::string vendor, scenario, world, log, summary, ready;
  std::uint32_t domain = 0, vehicle_id = 0;
  double duration_s = 0.0;
};

std::unique_ptr<CLI::App> make_app(Side side, const std::string& what, Given& g) {
  auto app = std::make_unique<CLI::App>(what, program_of(side));
  app->option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // given twice: the last wins
  const std::string machine = side == Side::kStation ? "station" : "vehicle";
  app->add_option("--config", g.configs,
                  "YAML config of this machine, e.g. deploy/config/" + machine +
                      ".yaml; repeat it to layer overlays (later files override what they name)")
      ->type_name("FILE")
      ->required()
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->allow_extra_args(false);
  app->add_option("--vendor", g.vendor, "DDS vendor (overrides dds.vendor)")
      ->type_name("V")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "inproc"}));
  app->add_option("--domain", g.domain, "DDS domain id (overrides dds.domain_id)")
      ->type_name("N")
      ->check(CLI::Range(0u, 232u));
  app->add_option("--vehicle-id", g.vehicle_id, "which station/vehicle pair (topics teleop/v<N>/...)")
      ->type_name("N");
  if (side == Side::kStation)
    app->add_option("--scenario", g.scenario, "the simulated operator's script (deploy/scenarios/*.yaml)")
        ->type_name("FILE");
  else
    app->add_option("--world", g.world, "the simulated vehicle's world (deploy/worlds/*.yaml)")->type_name("FILE");
  app->add_option("--duration", g.duration_s, "stop after S seconds (0: when the scenario ends)")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--log", g.log, "record the session to this MCAP file")->type_name("FILE");
  app->add_option("--summary", g.summary, "write the exit summary there as YAML")->type_name("FILE");
  app->add_option("--ready", g.ready, "keep FILE saying which streams have matched a peer (YAML)")
      ->type_name("FILE");
  app->footer("exit codes: 0 ok, 2 bad config or arguments, 1 runtime failure");
  return app;
}

template <typename T>
std::optional<T> if_given(const CLI::App& app, const std::string& option, const T& value) {
  return app.count(option) > 0 ? std::optional<T>(value) : std::nullopt;
}

}  // namespace

Side side_of(const std::string& program) {
  if (program == program_of(Side::kStation)) return Side::kStation;
  if (program == program_of(Side::kVehicle)) return Side::kVehicle;
  throw std::invalid_argument("no command line for '" + program + "'");
}

CommandLine parse_command_line(Side side, int argc, const char* const* argv) {
  Given g;
  const auto app = make_app(side, "", g);
  CommandLine c;
  try {
    app->parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    c.help = true;
    return c;
  } catch (const CLI::ExtrasError& e) {
    for (const std::string& a : app->remaining())
      if (a == other_option(side) || a.rfind(std::string(other_option(side)) + "=", 0) == 0)
        throw std::invalid_argument(std::string(other_option(side)) + " is an option of " +
                                    program_of(side == Side::kStation ? Side::kVehicle : Side::kStation) +
                                    ", not of " + program_of(side) + " (see --help)");
    throw std::invalid_argument(std::string(e.what()) + " (see --help)");
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(std::string(e.what()) + " (see --help)");
  }
  c.config_paths = g.configs;
  c.vendor = if_given(*app, "--vendor", g.vendor);
  c.domain = if_given(*app, "--domain", g.domain);
  c.vehicle_id = if_given(*app, "--vehicle-id", g.vehicle_id);
  if (side == Side::kStation) c.scenario = if_given(*app, "--scenario", g.scenario);
  if (side == Side::kVehicle) c.world = if_given(*app, "--world", g.world);
  c.duration_s = if_given(*app, "--duration", g.duration_s);
  c.log = if_given(*app, "--log", g.log);
  c.summary = if_given(*app, "--summary", g.summary);
  c.ready = if_given(*app, "--ready", g.ready);
  return c;
}

std::string usage(Side side, const std::string& what) {
  Given g;
  return make_app(side, what, g)->help();
}

transport::Qos load_stream_qos(const config::Map& dds, const std::string& stream,
                               const transport::Qos& defaults) {
  const auto qos = dds.optional_child("qos");
  if (!qos) return defaults;
  const auto s = qos->optional_child(stream);
  return s ? config::load_qos(*s, defaults) : defaults;
}

config::Map load_layers(const CommandLine& cli) { return config::Map::load_files(cli.config_paths); }

bool is_ip_address(const std::string& text) {
  unsigned char address[16];
  return ::inet_pton(AF_INET, text.c_str(), address) == 1 || ::inet_pton(AF_INET6, text.c_str(), address) == 1;
}

namespace {

template <class V>
void telemetry_only(V& v, CommonConfig& c) {
  common_fields(v, c, nullptr, [](auto&) {});
}

}  // namespace

live::LiveConfig load_live(const config::Map& root) {
  CommonConfig c;
  config::read(root, c, [](auto& v, CommonConfig& s) { telemetry_only(v, s); });
  return c.live;
}

log::RecorderOptions load_record(const config::Map& root) {
  CommonConfig c;
  config::read(root, c, [](auto& v, CommonConfig& s) { telemetry_only(v, s); });
  return c.record;
}

void load_dds(const config::Map& root, const CommandLine& cli, CommonConfig& c) {
  const config::Map dds = root.child("dds");
  c.dds = config::load_participant(dds, cli.domain);  // the slot rule sees the final domain
  for_each_stream(c.qos, [&](const char* key, transport::Qos& q) { q = load_stream_qos(dds, key, q); });
  if (cli.vendor) c.dds.vendor = transport::vendor_from_string(*cli.vendor);
}

void apply_command_line(const CommandLine& cli, CommonConfig& c) {
  if (cli.vehicle_id) c.run.vehicle_id = *cli.vehicle_id;
  if (cli.duration_s) c.run.duration_s = *cli.duration_s;
  if (cli.log) c.run.log = *cli.log;
}

CommonConfig load_common(const config::Map& root, const std::string& section,
                         const CommandLine& cli) {
  CommonConfig c;
  config::read(root, c, [&](auto& v, CommonConfig& s) { common_fields(v, s, section.c_str(), [](auto&) {}); });
  load_dds(root, cli, c);
  apply_command_line(cli, c);
  return c;
}

}  // namespace teleop::service
