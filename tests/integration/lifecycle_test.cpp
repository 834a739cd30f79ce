// Acceptance 5 (bad input, clean stop):
//  * a bad config -- unknown key, out-of-range value, scenario file that does not exist --
//    makes each service exit with code 2 and a message naming the key / the file;
//  * SIGINT and SIGTERM stop both services mid-run with exit code 0, the summary lines on
//    stdout, and a complete log (footer + summary, statistics matching the data).
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <thread>

#include "harness.hpp"

namespace teleop::integration {
namespace {

using namespace std::chrono_literals;
using log::signals::ModeSignal;

struct BadConfig {
  std::string name;
  Service service;
  std::string from, to;    // edit of the deployed config ("" = none)
  std::string scenario;    // --scenario override ("" = none)
  std::string must_name;   // the message must contain this
  std::string world = {};  // --world override ("" = the test scenario's)
  std::string overlay = {};  // text of a --config overlay ("" = none)
};

std::string name_of(const ::testing::TestParamInfo<BadConfig>& info) { return info.param.name; }
void PrintTo(const BadConfig& c, std::ostream* os) { *os << c.name; }

class BadConfigExits : public ::testing::TestWithParam<BadConfig> {};

TEST_P(BadConfigExits, WithCode2NamingWhatIsWrong) {
  const BadConfig& c = GetParam();
  const TestDir dir("integ-badcfg");
  const std::string deployed = testing::source_path(c.service == Service::kStation ? "deploy/config/station.yaml"
                                                                                    : "deploy/config/vehicle.yaml");
  ServiceRun run;
  run.domain = 70;  // never reached: the config is rejected before any DDS entity exists
  run.config = dir + "/bad.yaml";
  write_text(run.config, c.from.empty() ? read_text(deployed) : replace_once(read_text(deployed), c.from, c.to));
  run.scenario = c.scenario.empty() ? scenario_path("push_short.yaml") : c.scenario;
  run.world = c.world.empty() ? world_of(scenario_path("push_short.yaml")) : c.world;
  if (!c.overlay.empty()) {
    run.overlays = {dir + "/overlay.yaml"};
    write_text(run.overlays[0], c.overlay);
  }
  run.duration_s = 2;  // if it wrongly starts, it ends by itself
  run.output = dir + "/out.txt";
  auto proc = start(c.service, run);
  const int rc = proc->wait(10s);
  const std::string out = proc->output();
  EXPECT_EQ(rc, 2) << out;
  EXPECT_NE(out.find(c.must_name), std::string::npos) << "message does not name '" << c.must_name << "':\n" << out;
  std::printf("[figures] %s: exit %d, message: %s", c.name.c_str(), rc, out.c_str());
}

const std::string kMissingScenario = "/nonexistent/teleop-integ/no_such_scenario.yaml";
const std::string kMissingWorld = "/nonexistent/teleop-integ/no_such_world.yaml";

INSTANTIATE_TEST_SUITE_P(
    Services, BadConfigExits,
    ::testing::Values(
        // A typo'd key (reference_timeout for reference_timeout_s) must not be ignored.
        BadConfig{"vehicle_unknown_key", Service::kVehicle, "  extrapolate_reference: true",
                  "  extrapolate_reference: true\n  reference_timeout: 0.1", "", "reference_timeout"},
        BadConfig{"vehicle_out_of_range", Service::kVehicle, "  extrapolate_reference: true",
                  "  extrapolate_reference: true\n  reference_timeout_s: -0.1",
                  "", "reference_timeout_s"},
        BadConfig{"vehicle_missing_world", Service::kVehicle, "", "", "", kMissingWorld, kMissingWorld},
        BadConfig{"vehicle_malformed_world", Service::kVehicle, "", "", "", "malformed.world.yaml: unknown key 'wal'",
                  testing::source_path("tests/integration/scenarios/malformed.world.yaml")},
        BadConfig{"vehicle_unknown_platform", Service::kVehicle, "backend: simulated ", "backend: px4 ", "",
                  "'platform.backend' = 'px4' must be one of simulated"},
        // A writer handover faster than the watchdog would let a second writer in before hold.
        BadConfig{"vehicle_handover_below_watchdog", Service::kVehicle, "writer_handover_s: 0.25",
                  "writer_handover_s: 0.05", "", "'validation.writer_handover_s' = 0.05 must be > vehicle.reference_timeout_s"},
        BadConfig{"station_unknown_key", Service::kStation, "  v_max: 1.0", "  v_max: 1.0\n  vmax: 1.0", "", "vmax"},
        BadConfig{"station_out_of_range", Service::kStation, "fifo_priority: 0", "fifo_priority: 120", "",
                  "fifo_priority"},
        BadConfig{"station_missing_scenario", Service::kStation, "", "", kMissingScenario, kMissingScenario},
        BadConfig{"station_unknown_haptic", Service::kStation, "backend: simulated ", "backend: falcon ", "",
                  "'haptic.backend' = 'falcon' must be one of simulated"},
        // An overlay key the base does not know: named with the overlay file and the closest key.
        BadConfig{"station_overlay_unknown_key", Service::kStation, "", "", "",
                  "overlay.yaml: unknown key 'feedback.K_recc' (did you mean 'feedback.K_rec'?)", "",
                  "feedback: {K_recc: [1, 1, 1, 1, 1, 1]}\n"}),
    name_of);

struct StopSignals {
  int station_signal, vehicle_signal;
  std::uint32_t domain;
};
std::string stop_name(const ::testing::TestParamInfo<StopSignals>& info) {
  return std::string("station_") + (info.param.station_signal == SIGINT ? "sigint" : "sigterm") + "_vehicle_" +
         (info.param.vehicle_signal == SIGINT ? "sigint" : "sigterm");
}
void PrintTo(const StopSignals& s, std::ostream* os) { *os << s.station_signal << "/" << s.vehicle_signal; }

class StopCleanly : public ::testing::TestWithParam<StopSignals> {};

TEST_P(StopCleanly, ExitCodeZeroSummaryAndCompleteLog) {
  const StopSignals& p = GetParam();
  const TestDir dir("integ-stop");
  // 30 s: safety caps, the signals must come first.
  const ServiceRun vehicle_run = service_run("cyclonedds", p.domain, scenario_path("push_short.yaml"), 30, dir, "vehicle");
  const ServiceRun station_run = service_run("fastdds", p.domain, scenario_path("push_short.yaml"), 30, dir, "station");
  auto vehicle = start(Service::kVehicle, vehicle_run);
  auto station = start(Service::kStation, station_run);
  ASSERT_GE(wait_logged<log::signals::ModeSignal>(vehicle_run.log, "vehicle/mode",
                                                  [](const log::signals::ModeSignal& m) { return m.mode == 1; },
                                                  kArmBound),
            0)
      << "the vehicle never tracked\n" << station->output() << vehicle->output();  // armed and tracking
  ASSERT_TRUE(station->running() && vehicle->running()) << station->output() << vehicle->output();
  const auto t_signal = std::chrono::steady_clock::now();
  vehicle->signal(p.vehicle_signal);
  station->signal(p.station_signal);
  const int vehicle_rc = vehicle->wait(5s), station_rc = station->wait(5s);
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_signal).count();
  EXPECT_EQ(vehicle_rc, 0) << vehicle->output();
  EXPECT_EQ(station_rc, 0) << station->output();
  EXPECT_NE(vehicle->output().find("vehicle: loop "), std::string::npos) << vehicle->output();
  EXPECT_NE(vehicle->output().find("vehicle: reference "), std::string::npos) << vehicle->output();
  EXPECT_NE(station->output().find("station: loop "), std::string::npos) << station->output();
  EXPECT_NE(station->output().find("station: feedback "), std::string::npos) << station->output();

  for (const auto& [path, topic] : {std::pair{vehicle_run.log, "vehicle/mode"}, {station_run.log, "station/mode"}}) {
    SCOPED_TRACE(path);
    Recording rec(path);
    const auto& mode = rec.channel<ModeSignal>(topic);
    ASSERT_NO_THROW(rec.read());
    const auto& s = rec.summary();
    EXPECT_TRUE(s.complete);
    EXPECT_FALSE(s.torn_tail);
    EXPECT_TRUE(s.has_summary);
    EXPECT_TRUE(s.statistics_present && s.statistics_match);
    EXPECT_EQ(s.valid_end, s.file_size);
    EXPECT_NE(first_track_ns(mode), -1) << "the pair never armed: the stop was not mid-run";
  }
  std::printf("[figures] %s: both stopped %.2f s after the signals, logs complete\n",
              stop_name({p, 0}).c_str(), stop_s);
}

INSTANTIATE_TEST_SUITE_P(Signals, StopCleanly,
                         ::testing::Values(StopSignals{SIGINT, SIGTERM, 67}, StopSignals{SIGTERM, SIGINT, 68}),
                         stop_name);

}  // namespace
}  // namespace teleop::integration
