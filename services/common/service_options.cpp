#include "service_options.hpp"

#include <arpa/inet.h>
#include <signal.h>

#include <cstdio>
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

CommandLine parse_command_line(int argc, char** argv) {
  CommandLine c;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument("option " + k + " needs a value");
      return argv[++i];
    };
    auto number = [&](const std::string& v) -> double {
      std::size_t used = 0;
      double d = 0;
      try {
        d = std::stod(v, &used);
      } catch (...) {
        used = 0;
      }
      if (used != v.size() || v.empty()) throw std::invalid_argument(k + " '" + v + "' is not a number");
      return d;
    };
    auto id = [&](const std::string& v) -> std::uint32_t {
      const double d = number(v);
      if (d < 0 || d > 4294967295.0 || d != static_cast<double>(static_cast<std::uint64_t>(d)))
        throw std::invalid_argument(k + " '" + v + "' must be a non-negative integer");
      return static_cast<std::uint32_t>(d);
    };
    if (k == "--help" || k == "-h") c.help = true;
    else if (k == "--config") c.config_paths.push_back(value());
    else if (k == "--vendor") c.vendor = value();
    else if (k == "--domain") c.domain = id(value());
    else if (k == "--vehicle-id") c.vehicle_id = id(value());
    else if (k == "--scenario") c.scenario = value();
    else if (k == "--world") c.world = value();
    else if (k == "--summary") c.summary = value();
    else if (k == "--ready") c.ready = value();
    else if (k == "--duration") {
      const std::string v = value();
      c.duration_s = number(v);
      if (*c.duration_s < 0) throw std::invalid_argument("--duration '" + v + "' must be >= 0");
    } else if (k == "--log") c.log = value();
    else throw std::invalid_argument("unknown option '" + k + "' (see --help)");
  }
  if (!c.help && c.config_paths.empty()) throw std::invalid_argument("--config FILE is required");
  return c;
}

std::string usage(const std::string& program, const std::string& what) {
  return "usage: " + program + " --config FILE [options]\n" + what +
         "\n"
         "options (override the config file):\n"
         "  --config FILE      YAML config of this machine, e.g. deploy/config/" + program.substr(program.find('-') + 1) + ".yaml;\n"
         "                     repeat it to layer overlays (later files override what they name)\n"
         "  --vendor V         DDS vendor: fastdds | cyclonedds\n"
         "  --domain N         DDS domain id (0..232)\n"
         "  --vehicle-id N     which station/vehicle pair (topics teleop/v<N>/...)\n"
         "  --scenario FILE    the simulated operator's script (deploy/scenarios/*.yaml)\n"
         "  --world FILE       the simulated vehicle's world (deploy/worlds/*.yaml)\n"
         "  --duration S       stop after S seconds (0: when the scenario ends)\n"
         "  --log FILE         record the session to this MCAP file\n"
         "  --summary FILE     write the exit summary there as YAML\n"
         "  --ready FILE       keep FILE saying which streams have matched a peer (YAML)\n"
         "  --help             this text\n"
         "exit codes: 0 ok, 2 bad config or arguments, 1 runtime failure\n";
}

transport::Qos load_stream_qos(const config::Map& dds, const std::string& stream,
                               const transport::Qos& defaults) {
  const auto qos = dds.optional_child("qos");
  if (!qos) return defaults;
  const auto s = qos->optional_child(stream);
  return s ? config::load_qos(*s, defaults) : defaults;
}

config::Map load_layers(const CommandLine& cli) { return config::Map::load_files(cli.config_paths); }

live::LiveConfig load_live(const config::Map& root) {
  live::LiveConfig c;
  const auto telemetry = root.optional_child("telemetry");
  const auto m = telemetry ? telemetry->optional_child("live") : std::nullopt;
  if (!m) return c;
  c.enabled = m->get<bool>("enabled", c.enabled);
  c.bind = m->get<std::string>("bind", c.bind);
  unsigned char address[16];
  m->check("bind", ::inet_pton(AF_INET, c.bind.c_str(), address) == 1 ||
                       ::inet_pton(AF_INET6, c.bind.c_str(), address) == 1,
           c.bind, "must be an IPv4 or IPv6 address (127.0.0.1 = this machine only)");
  c.port = static_cast<std::uint16_t>(config::in_range(*m, "port", m->get<int>("port", c.port), 0, 65535));
  c.rate_hz = m->get<double>("rate_hz", c.rate_hz);
  m->check("rate_hz", c.rate_hz > 0.0 && c.rate_hz <= 1000.0, c.rate_hz, "must be in (0, 1000]");
  return c;
}

log::RecorderOptions load_record(const config::Map& root) {
  log::RecorderOptions o;
  const auto telemetry = root.optional_child("telemetry");
  const auto m = telemetry ? telemetry->optional_child("record") : std::nullopt;
  if (!m) return o;
  const std::string name = config::one_of(*m, "compression", m->get<std::string>("compression", "zstd"),
                                          {"none", "zstd", "lz4"});
  log::mcap::parse_compression(name, o.compression);  // one_of checked the name
  o.chunk_size = static_cast<std::size_t>(
      config::in_range(*m, "chunk_size", m->get<double>("chunk_size", static_cast<double>(o.chunk_size)),
                       4096.0, 64.0 * 1024 * 1024));
  o.flush_interval = std::chrono::milliseconds(config::in_range(
      *m, "flush_interval_ms", m->get<int>("flush_interval_ms", static_cast<int>(o.flush_interval.count())), 1, 100));
  return o;
}

CommonConfig load_common(const config::Map& root, const std::string& section,
                         const CommandLine& cli) {
  CommonConfig c;
  const config::Map run = root.child(section);
  c.run.vehicle_id = run.required<std::uint32_t>("vehicle_id");
  c.run.duration_s = config::non_negative(run, "duration_s", run.get<double>("duration_s", 0.0));
  c.run.log = run.get<std::string>("log", "");

  const config::Map dds = root.child("dds");
  if (cli.vendor) {
    // Validate the override with the same rule and message as the file.
    const auto m = config::Map::from_string("vendor: " + *cli.vendor, "--vendor");
    config::one_of(m, "vendor", m.required<std::string>("vendor"), {"fastdds", "cyclonedds", "inproc"});
  }
  c.dds = config::load_participant(dds);
  c.qos.reference = load_stream_qos(dds, "reference", c.qos.reference);
  c.qos.feedback = load_stream_qos(dds, "feedback", c.qos.feedback);
  c.qos.state = load_stream_qos(dds, "state", c.qos.state);
  if (cli.vendor) c.dds.vendor = transport::vendor_from_string(*cli.vendor);
  if (cli.domain) {
    if (*cli.domain > 232) throw config::ConfigError("--domain " + std::to_string(*cli.domain) + " must be <= 232");
    c.dds.domain_id = *cli.domain;
    const std::uint32_t limit = transport::participant_slot_limit(c.dds.domain_id);
    if (transport::participant_slots(c.dds.max_pairs) > limit)
      throw config::ConfigError("--domain " + std::to_string(*cli.domain) + ": 'dds.max_pairs' = " +
                                std::to_string(c.dds.max_pairs) + " needs " +
                                std::to_string(transport::participant_slots(c.dds.max_pairs)) +
                                " participant slots; domain " + std::to_string(*cli.domain) + " has " +
                                std::to_string(limit) + " on one host");
  }
  if (const auto rt = root.optional_child("realtime")) {
    c.realtime.rate_hz = config::positive(*rt, "rate_hz", rt->get<double>("rate_hz", c.realtime.rate_hz));
    c.realtime.fifo_priority =
        config::in_range(*rt, "fifo_priority", rt->get<int>("fifo_priority", 0), 0, 99);
    c.realtime.lock_memory = rt->get<bool>("lock_memory", false);
    c.realtime.cpu = rt->get<int>("cpu", -1);
    rt->check("cpu", c.realtime.cpu >= -1, c.realtime.cpu, "must be >= -1");
  }
  c.live = load_live(root);
  c.record = load_record(root);
  if (cli.vehicle_id) c.run.vehicle_id = *cli.vehicle_id;
  if (cli.duration_s) c.run.duration_s = *cli.duration_s;
  if (cli.log) c.run.log = *cli.log;
  return c;
}

}  // namespace teleop::service
