// One source for every parameter: the stability and coupling suites run the deployed
// configs (deploy/config/*.yaml) plus overlays, and every key an overlay changes must be one
// the suite names (and prints). A suite that starts overriding anything else fails here.

#include <gtest/gtest.h>
#include <unistd.h>

#include "coupling_eval.hpp"
#include "lockstep_host.hpp"
#include "msgs/watchdog.hpp"
#include "stability_suite.hpp"
#include "station_config.hpp"
#include "vehicle_config.hpp"

namespace teleop {
namespace {

using Layers = std::vector<std::pair<std::string, std::string>>;

// The overridden keys ("key=value") that no named prefix covers.
std::vector<std::string> unnamed(const std::string& side, const Layers& layers, const std::vector<std::string>& named) {
  std::vector<std::string> out;
  for (const std::string& kv : service::overridden_keys(side, layers)) {
    bool covered = false;
    for (const auto& prefix : named) covered = covered || kv.rfind(prefix, 0) == 0;
    if (!covered) out.push_back(kv);
  }
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

template <class Named>
void expect_only_named(const service::LockstepOverrides& o, const Named& named, const char* suite) {
  const auto st = unnamed("station", o.station, named.station);
  const auto ve = unnamed("vehicle", o.vehicle, named.vehicle);
  EXPECT_TRUE(st.empty()) << suite << " overrides station keys it does not name: " << join(st);
  EXPECT_TRUE(ve.empty()) << suite << " overrides vehicle keys it does not name: " << join(ve);
  // And it does override something (the overlays reach the loaders).
  EXPECT_FALSE(service::overridden_keys("station", o.station).empty()) << suite;
  // The layers load strictly: an overlay key no loader reads would throw here.
  EXPECT_NO_THROW(service::LockstepHost(o, false)) << suite;
}

TEST(DeployedConfigGuard, StabilitySuiteChangesOnlyWhatItNames) {
  for (const stability::Method& m : stability::methods())
    for (const auto& c : {stability::clean(), stability::jittery(), stability::lossy()})
      expect_only_named(stability::point_overrides(stability::Point{0.4, c, m, 25000}), stability::named_overrides(),
                        "stability");
}

TEST(DeployedConfigGuard, CouplingSuiteChangesOnlyWhatItNames) {
  const sim::Scenario omni = coupling_eval::load("deploy/scenarios/omnidirectional.yaml");
  for (const auto m : coupling_eval::kAllMethods) {
    coupling_eval::RunOptions o;
    o.trials = 2;
    expect_only_named(coupling_eval::overrides(omni, m, o), coupling_eval::named_overrides(), "coupling");
  }
}

TEST(DeployedConfigGuard, AnUnnamedOverrideIsCaught) {
  // The guard itself: a suite that also softened the vehicle's stiffness would be reported.
  service::LockstepOverrides o = stability::point_overrides(stability::Point{0.4, stability::clean(), stability::Method{}});
  o.vehicle.push_back({"sneaky.yaml", "vehicle: {impedance: {K: [40, 40, 40, 4, 4, 4]}}\n"});
  const auto ve = unnamed("vehicle", o.vehicle, stability::named_overrides().vehicle);
  ASSERT_EQ(ve.size(), 1u) << join(ve);
  EXPECT_EQ(ve[0], "vehicle.impedance.K=[40, 40, 40, 4, 4, 4]");
}

// One home for the watchdog timeout and the stream QoS: every deployed config, with each of
// its overlays, runs on the code defaults (msgs/watchdog.hpp, transport::high_rate_qos and
// state_qos), so the two services cannot drift apart by editing one file.
std::string qos_text(const transport::Qos& q) {
  auto ms = [](std::optional<transport::Nanos> d) { return d ? std::to_string(d->count()) : std::string("none"); };
  return transport::to_string(q.reliability) + " " + transport::to_string(q.durability) + " " +
         transport::to_string(q.history) + " depth " + std::to_string(q.depth) + " deadline " + ms(q.deadline) +
         " lifespan " + ms(q.lifespan) + " " + transport::to_string(q.liveliness) + " lease " + ms(q.liveliness_lease) +
         " heartbeat " + std::to_string(q.heartbeat_period.count()) + " block " + std::to_string(q.max_blocking_time.count());
}

void expect_code_default_qos(const service::CommonConfig& c, const std::string& what) {
  EXPECT_EQ(qos_text(c.qos.reference), qos_text(transport::high_rate_qos())) << what;
  EXPECT_EQ(qos_text(c.qos.feedback), qos_text(transport::high_rate_qos())) << what;
  EXPECT_EQ(qos_text(c.qos.state), qos_text(transport::state_qos())) << what;
}

service::CommandLine deployed(std::initializer_list<const char*> files) {
  const char* src = std::getenv("TELEOP_SOURCE_DIR");
  service::CommandLine cli;
  for (const char* f : files) cli.config_paths.push_back(std::string(src ? src : ".") + "/deploy/config/" + f);
  return cli;
}

TEST(DeployedConfigGuard, WatchdogAndQosAreTheCodeDefaults) {
  // The configs name scenario and world files relative to the source tree.
  ASSERT_EQ(::chdir(std::getenv("TELEOP_SOURCE_DIR")), 0);
  for (const auto& files : {deployed({"station.yaml"}), deployed({"station.yaml", "station_two_machines.yaml"}),
                            deployed({"station.yaml", "station_two_machines_xml.yaml"})}) {
    const auto s = service::load_station(service::load_layers(files), files);
    EXPECT_EQ(s.config.core.feedback_timeout, msgs::kWatchdogTimeoutS) << files.config_paths.back();
    EXPECT_EQ(s.config.receive_timing.late_after_ns, msgs::kWatchdogTimeoutNs) << files.config_paths.back();
    expect_code_default_qos(s.config.common, files.config_paths.back());
  }
  for (const auto& files : {deployed({"vehicle.yaml"}), deployed({"vehicle.yaml", "vehicle_two_machines.yaml"}),
                            deployed({"vehicle.yaml", "vehicle_two_machines_xml.yaml"}),
                            deployed({"vehicle.yaml", "vehicle_mujoco.yaml"})}) {
    const auto v = service::load_vehicle(service::load_layers(files), files);
    EXPECT_EQ(v.config.core.reference_timeout, msgs::kWatchdogTimeoutS) << files.config_paths.back();
    EXPECT_EQ(v.config.receive_timing.late_after_ns, msgs::kWatchdogTimeoutNs) << files.config_paths.back();
    expect_code_default_qos(v.config.common, files.config_paths.back());
  }
}

}  // namespace
}  // namespace teleop
