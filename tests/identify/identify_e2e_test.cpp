// End to end: the real teleop-station and teleop-vehicle processes run the identification
// scenario over DDS (loopback, domain 121) and record; teleop-identify, as a process, reads
// both logs and must recover what the configs render: M_adm, D_adm (station.yaml) and M_v,
// D_v, K_v (vehicle.yaml), every axis within 3 %. The expected values are read from the
// configs the services ran with, not written here.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "harness.hpp"
#include "lockstep_host.hpp"

namespace teleop::identify_test {
namespace {

using namespace std::chrono_literals;
using integration::Service;
using integration::ServiceRun;

std::vector<double> six(const YAML::Node& n) {
  std::vector<double> v;
  for (const auto& x : n) v.push_back(x.as<double>());
  return v;
}

TEST(IdentifyEndToEnd, RecoversConfiguredAdmittanceAndImpedanceWithin3Percent) {
  const std::string dir = testing::make_temp_dir("identify_e2e");
  const std::string scenario = testing::source_path("tests/identify/identification_ci.yaml");
  const std::string station_cfg = testing::source_path("deploy/config/station.yaml");
  const std::string vehicle_cfg = testing::source_path("deploy/config/vehicle.yaml");
  ServiceRun vr;
  vr.vendor = "fastdds";
  vr.domain = 121;
  vr.scenario = scenario;
  vr.world = integration::world_of(scenario);
  vr.log = dir + "/vehicle.mcap";
  vr.output = dir + "/vehicle.out";
  vr.ready = dir + "/vehicle_ready.yaml";
  ServiceRun sr = vr;
  sr.log = dir + "/station.mcap";
  sr.output = dir + "/station.out";
  sr.ready = dir + "/station_ready.yaml";
  {
    auto vehicle = integration::start(Service::kVehicle, vr);
    // The station's 34 s scenario starts when the vehicle is up (its endpoints exist).
    ASSERT_EQ(testing::wait_up(vr.ready, "the vehicle", testing::kDiscoveryBound, vehicle.get()), "");
    auto station = integration::start(Service::kStation, sr);
    // The station stops itself 1 s after the 34 s scenario.
    const int sc = station->wait(90s);
    const int vc = vehicle->stop();
    ASSERT_EQ(sc, 0) << station->output();
    ASSERT_EQ(vc, 0) << vehicle->output();
  }

  const std::string out_yaml = dir + "/identified.yaml";
  testing::ChildProcess tool(testing::binary_path("services/identify/teleop-identify"),
                             {sr.log, vr.log, "--bootstrap", "0", "--threads", "2", "--compare", station_cfg,
                              "--compare", vehicle_cfg, "--out", out_yaml, "--csv", dir + "/fit.csv"},
                             dir + "/identify.out");
  const int code = tool.wait(120s);
  const std::string report = tool.output();
  std::printf("%s\n", report.c_str());
  ASSERT_EQ(code, 0) << report;

  const YAML::Node got = YAML::LoadFile(out_yaml);
  const YAML::Node st = YAML::LoadFile(station_cfg)["haptic"]["admittance"];
  const YAML::Node ve = YAML::LoadFile(vehicle_cfg)["vehicle"]["impedance"];
  struct Check {
    const char* name;
    std::vector<double> want, have;
  };
  const std::vector<Check> checks = {
      {"M_adm", six(st["M"]), six(got["haptic"]["admittance"]["M"])},
      {"D_adm", six(st["D"]), six(got["haptic"]["admittance"]["D"])},
      {"M_v", six(ve["M"]), six(got["vehicle"]["impedance"]["M"])},
      {"D_v", six(ve["D"]), six(got["vehicle"]["impedance"]["D"])},
      {"K_v", six(ve["K"]), six(got["vehicle"]["impedance"]["K"])},
  };
  const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (const auto& c : checks) {
    ASSERT_EQ(c.want.size(), 6u) << c.name;
    ASSERT_EQ(c.have.size(), 6u) << c.name;
    for (int i = 0; i < 6; ++i) {
      const double err = (c.have[i] - c.want[i]) / c.want[i];
      std::printf("e2e %s[%s]: configured %.5g identified %.5g error %+.2f %%\n", c.name, axes[i], c.want[i],
                  c.have[i], 100 * err);
      EXPECT_LT(std::abs(err), 0.03) << c.name << "[" << axes[i] << "]: configured " << c.want[i]
                                     << ", identified " << c.have[i];
    }
  }

  // The identified values drop into the configs: each side's file is a --config overlay of
  // the deployed one, and a session runs with it (the lockstep host, the same nodes).
  const auto overlay = [](const std::string& path) {
    return std::pair<std::string, std::string>{path, integration::read_text(path)};
  };
  const std::string run_station = "station: {duration_s: 3}\nhaptic: {simulated: {scenario: " + scenario + "}}\n";
  const std::string run_vehicle = "platform: {simulated: {world: " + vr.world + "}}\n";
  service::LockstepOverrides o{{{"run.yaml", run_station}, overlay(dir + "/identified.station.yaml")},
                               {{"run.yaml", run_vehicle}, overlay(dir + "/identified.vehicle.yaml")}};
  service::LockstepHost session(o, false);
  session.run();
  const auto& imp = session.vehicle().config().core.impedance;
  for (int i = 0; i < 6; ++i)
    EXPECT_DOUBLE_EQ(imp.K_v[i], six(got["vehicle"]["impedance"]["K"])[i]) << "the overlay reached the vehicle's core";
  EXPECT_TRUE(session.vehicle_summary().tracking) << "a session with the identified values arms and tracks";
  EXPECT_EQ(session.vehicle_summary().reference.rejected(), 0u);
}

}  // namespace
}  // namespace teleop::identify_test
