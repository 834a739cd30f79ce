#include "harness.hpp"

#include <time.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "transport/transport.hpp"

namespace teleop::integration {

std::string service_binary(Service s) {
  return testing::binary_path(s == Service::kStation ? "services/station/teleop-station"
                                                     : "services/vehicle/teleop-vehicle");
}

std::vector<std::string> service_args(Service s, const ServiceRun& run) {
  const std::string config =
      run.config.empty()
          ? testing::source_path(s == Service::kStation ? "deploy/config/station.yaml" : "deploy/config/vehicle.yaml")
          : run.config;
  std::vector<std::string> a = {"--config", config};
  for (const auto& o : run.overlays) a.insert(a.end(), {"--config", o});
  a.insert(a.end(), {"--vendor", run.vendor, "--domain", std::to_string(run.domain), "--vehicle-id",
                     std::to_string(run.vehicle_id)});
  if (s == Service::kStation && !run.scenario.empty()) a.insert(a.end(), {"--scenario", run.scenario});
  if (s == Service::kVehicle && !run.world.empty()) a.insert(a.end(), {"--world", run.world});
  if (!run.summary.empty()) a.insert(a.end(), {"--summary", run.summary});
  if (!run.ready.empty()) a.insert(a.end(), {"--ready", run.ready});
  if (run.duration_s > 0) a.insert(a.end(), {"--duration", std::to_string(run.duration_s)});
  if (!run.log.empty()) a.insert(a.end(), {"--log", run.log});
  return a;
}

std::string world_of(const std::string& scenario) {
  const std::string suffix = ".yaml";
  if (scenario.size() <= suffix.size()) return "";
  const std::string world = scenario.substr(0, scenario.size() - suffix.size()) + ".world.yaml";
  return std::filesystem::exists(world) ? world : "";
}

ServiceRun service_run(const std::string& vendor, std::uint32_t domain, const std::string& scenario,
                       double duration_s, const std::string& dir, const std::string& name, bool record) {
  ServiceRun run;
  run.vendor = vendor;
  run.domain = domain;
  run.scenario = scenario;
  run.world = world_of(scenario);
  run.duration_s = duration_s;
  run.log = record ? dir + "/" + name + ".mcap" : "";
  run.output = dir + "/" + name + ".out";
  run.summary = dir + "/" + name + "_summary.yaml";
  run.ready = dir + "/" + name + "_ready.yaml";
  return run;
}

std::unique_ptr<ChildProcess> start(Service s, const ServiceRun& run) {
  return std::make_unique<ChildProcess>(service_binary(s), service_args(s, run), run.output);
}

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void Recording::read() {
  log::Reader reader(path_);
  reader.for_each_message([&](const log::MessageView& m) {
    const auto h = handlers_.find(m.channel.topic);
    if (h != handlers_.end()) h->second(m);
  });
  summary_ = reader.summary();
  for (const auto& [topic, handler] : handlers_) {
    bool found = false;
    for (const auto& c : summary_.channels) found = found || c.topic == topic;
    if (!found) throw std::runtime_error(path_ + ": no channel '" + topic + "'");
  }
}

std::int64_t first_track_ns(const std::vector<Stamped<log::signals::ModeSignal>>& mode) {
  for (const auto& m : mode)
    if (m.value.mode == static_cast<std::uint8_t>(msgs::Mode::kTrack)) return m.log_ns;
  return -1;
}

ScenarioPoint wait_scenario_feedback(const std::string& station_mcap, std::uint32_t vehicle_id, double scenario_s,
                                     const std::function<bool(const msgs::Feedback&)>& want,
                                     std::chrono::milliseconds slack) {
  ScenarioPoint p;
  p.armed_ns = wait_logged<log::signals::ModeSignal>(
      station_mcap, "station/mode",
      [](const log::signals::ModeSignal& m) { return m.mode == static_cast<std::uint8_t>(msgs::Mode::kTrack); },
      kArmBound);
  if (p.armed_ns < 0) {
    p.failure = "the station never armed within " + std::to_string(kArmBound.count() / 1000) + " s (" + station_mcap + ")";
    return p;
  }
  // The script runs to its point on its own clock: no reads meanwhile (a read of the growing
  // recording costs ~10 ms of CPU per MB, which the 1 kHz loops beside it would feel).
  const std::int64_t point_ns = p.armed_ns + static_cast<std::int64_t>(scenario_s * 1e9);
  std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<std::int64_t>(0, point_ns - monotonic_ns())));
  p.at_ns = wait_logged<msgs::Feedback>(station_mcap, transport::topic_name(vehicle_id, "feedback") + "/received", want,
                                        slack, point_ns);
  if (p.at_ns < 0)
    p.failure = "no Feedback as wanted at >= " + std::to_string(scenario_s) + " s of the scenario within " +
                std::to_string(slack.count() / 1000.0) + " s after that point (" + station_mcap + ")";
  return p;
}

TrackReport track_report(const std::vector<Stamped<log::signals::ModeSignal>>& vehicle_mode,
                         const std::vector<Stamped<msgs::Reference>>& received, std::int64_t t0,
                         std::int64_t t1, double reference_timeout_s) {
  TrackReport r;
  const auto timeout_ns = static_cast<std::int64_t>(reference_timeout_s * 1e9);
  std::size_t next_ref = 0;  // first reference received after the current mode sample
  const Stamped<msgs::Reference>* last_ref = nullptr;
  std::uint8_t prev_mode = 255;
  for (const auto& m : vehicle_mode) {
    while (next_ref < received.size() && received[next_ref].log_ns <= m.log_ns) {
      if (last_ref && received[next_ref].log_ns >= t0 && received[next_ref].log_ns <= t1) {
        const double gap_ms = (received[next_ref].log_ns - last_ref->log_ns) * 1e-6;
        if (gap_ms > r.max_reference_gap_ms) r.max_reference_gap_ms = gap_ms;
      }
      last_ref = &received[next_ref++];
    }
    if (m.log_ns >= t0 && m.log_ns <= t1) {
      const bool track = m.value.mode == static_cast<std::uint8_t>(msgs::Mode::kTrack);
      (track ? r.track : r.hold)++;
      if (!track && prev_mode == static_cast<std::uint8_t>(msgs::Mode::kTrack)) {
        if (!last_ref || m.log_ns - last_ref->log_ns > timeout_ns) ++r.watchdog_holds;
        else if (last_ref->value.mode == msgs::Mode::kHold) ++r.commanded_holds;
        else ++r.unexplained_holds;
      }
    }
    prev_mode = m.value.mode;
  }
  return r;
}

TestDir::TestDir(const std::string& tag) : path_(testing::make_temp_dir(tag)) {}

TestDir::~TestDir() {
  if (::testing::Test::HasFailure()) {
    std::printf("logs kept in %s\n", path_.c_str());
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string scenario_path(const std::string& name) {
  return testing::source_path("tests/integration/scenarios/" + name);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
}

std::string replace_once(const std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos)
    throw std::runtime_error("'" + from + "' does not occur exactly once");
  return text.substr(0, at) + to + text.substr(at + from.size());
}

}  // namespace teleop::integration
