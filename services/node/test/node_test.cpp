// The program that is measured is the program that runs: the same scenario through the
// lockstep host (virtual clock, impairment model) and through the real-time host (1 kHz
// threads, the in-process transport behind the same Inbox/Outbox the DDS services use),
// both recording with the nodes' own recorder, gives the same trajectory.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <thread>

#include <unistd.h>

#include "lockstep_host.hpp"
#include "log/reader.hpp"
#include "realtime_host.hpp"

namespace teleop::service {
namespace {

using Layers = std::vector<std::pair<std::string, std::string>>;

std::string source(const std::string& rel) {
  const char* src = std::getenv("TELEOP_SOURCE_DIR");
  return std::string(src ? src : TELEOP_NODE_TEST_SOURCE_DIR) + "/" + rel;
}

std::string temp_dir() {
  const auto d = std::filesystem::temp_directory_path() / ("node_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d.string();
}

// The vehicle's position and contact force over the scenario clock (from the first track).
struct Track {
  std::vector<std::pair<double, math::Vec3>> p_WS;  // (scenario time [s], CoM position in W [m])
  std::vector<std::pair<double, double>> f_x;      // (scenario time [s], measured contact force along x_S [N])
};

// From the lockstep host's trace: what the vehicle node read each cycle.
Track trace_track(const std::vector<LockstepSample>& trace) {
  double t_arm = -1.0;
  for (const auto& r : trace)
    if (r.vehicle_mode == msgs::Mode::kTrack) {
      t_arm = r.t;
      break;
    }
  Track t;
  for (const auto& r : trace) {
    t.p_WS.emplace_back(r.t - t_arm, math::Vec3(r.p_WS[0], r.p_WS[1], r.p_WS[2]));
    t.f_x.emplace_back(r.t - t_arm, -r.wrench_ext_S[0]);
  }
  return t;
}

// From the real-time vehicle's own recording (the lockstep host runs faster than its
// recorder drains, so it is compared by its trace).
Track read_track(const std::string& vehicle_log) {
  log::Reader reader(vehicle_log);
  double t_arm = -1.0;
  Track t;
  std::vector<std::pair<std::int64_t, math::Vec3>> p;
  std::vector<std::pair<std::int64_t, double>> f;
  reader.for_each_message([&](const log::MessageView& m) {
    if (m.channel.topic == "vehicle/mode" && t_arm < 0 && m.decode<log::signals::ModeSignal>().mode == 1)
      t_arm = m.log_time_ns * 1e-9;
    if (m.channel.topic == "vehicle/pose_W") {
      const auto s = m.decode<log::signals::Pose>();
      p.emplace_back(m.log_time_ns, math::Vec3(s.p[0], s.p[1], s.p[2]));
    }
    if (m.channel.topic == "vehicle/wrench_ext_S")
      f.emplace_back(m.log_time_ns, -m.decode<log::signals::Wrench>().wrench[0]);
  });
  for (const auto& [ns, v] : p) t.p_WS.emplace_back(ns * 1e-9 - t_arm, v);
  for (const auto& [ns, v] : f) t.f_x.emplace_back(ns * 1e-9 - t_arm, v);
  return t;
}

math::Vec3 position_at(const Track& t, double ts) {
  for (const auto& [time, p] : t.p_WS)
    if (time >= ts) return p;
  return t.p_WS.back().second;
}

double mean_force(const Track& t, double t0, double t1) {
  double sum = 0;
  int n = 0;
  for (const auto& [time, f] : t.f_x)
    if (time >= t0 && time < t1) sum += f, ++n;
  return n ? sum / n : std::nan("");
}

// Both sides of one run: the deployed configs, the CI push scenario and its world, a log.
// `tag` non-empty: the vehicle records to <dir>/<tag>_vehicle.mcap.
LockstepOverrides layers(const std::string& dir, const std::string& tag, bool inproc) {
  const std::string dds = inproc ? "dds: {vendor: inproc, domain_id: 31}\n" : "";
  const std::string log = tag.empty() ? "" : "vehicle: {log: " + dir + "/" + tag + "_vehicle.mcap}\n";
  return {{{"run.yaml", dds + "haptic: {simulated: {scenario: " + source("tests/integration/scenarios/push_short.yaml") + "}}\n"}},
          {{"run.yaml", log + dds +
                            "platform: {simulated: {world: " + source("tests/integration/scenarios/push_short.world.yaml") +
                            "}}\n"}}};
}

// The real-time host with the in-process transport: each node on its own 1 kHz thread.
void run_realtime_pair(const LockstepOverrides& o) {
  StationSetup s = load_station(deployed_config("station", o.station), {});
  VehicleSetup v = load_vehicle(deployed_config("vehicle", o.vehicle), {});
  VehicleDds vdds(v.config);
  StationDds sdds(s.config);
  VehicleNode vehicle(v.config, std::move(v.platform), vdds.ports());
  StationNode station(s.config, std::move(s.device), sdds.ports());
  std::atomic<bool> station_done{false};
  std::thread vehicle_thread([&] {
    run_loop(v.config.common.realtime, vdds.publisher(), [&](std::int64_t t) { vehicle.cycle(t); },
             [&](std::int64_t) { return station_done.load(); }, [] { return std::string(); },
             [&](std::int64_t t) { vehicle.stop(t); });
  });
  run_realtime(station, sdds.publisher());
  station_done = true;
  vehicle_thread.join();
  EXPECT_EQ(station.summary({}, 1).feedback.rejected(), 0u);
  EXPECT_EQ(vehicle.summary({}, 1).reference.rejected(), 0u);
}

TEST(NodeEquivalence, LockstepAndRealTimeHostsFlyTheSameTrajectory) {
  const std::string dir = temp_dir();
  LockstepHost lockstep(layers(dir, "", false), true);
  lockstep.run(60.0);
  run_realtime_pair(layers(dir, "realtime", true));
  const Track a = trace_track(lockstep.trace());
  const Track b = read_track(dir + "/realtime_vehicle.mcap");

  // The hosts differ in timing only: the real-time loops wake up late by up to a few ms
  // (p99.9 ~3 ms on this VM, single stalls of ~10-20 ms under load), the in-process link
  // adds microseconds where the lockstep link adds one period, and the simulated devices
  // integrate the real elapsed time. The position is the integral of the commanded rate, so
  // a timing offset at each of the script's changes of intent shifts the path by
  // v * offset: at ~0.09 m/s a 20 ms stall is 1.8 mm. Tolerances: 2 mm over the approach
  // (one change), 8 mm over the whole run (four changes, contact and friction), and 3 % on
  // the steady contact force (the lockstep trace holds the true contact force, the
  // recording the F/T reading with 0.05 N noise).
  double worst = 0.0, worst_t = 0.0, worst_approach = 0.0;
  for (double ts = 0.0; ts <= 21.0; ts += 0.1) {
    const double d = (position_at(a, ts) - position_at(b, ts)).norm();
    if (d > worst) worst = d, worst_t = ts;
    if (ts <= 6.0) worst_approach = std::max(worst_approach, d);
  }
  std::printf("[figures] largest deviation at scenario time %.1f s; over the approach (0-6 s) %.2f mm\n", worst_t,
              worst_approach * 1e3);
  const double fa = mean_force(a, 13.0, 16.8), fb = mean_force(b, 13.0, 16.8);
  std::printf("[figures] max |p_lockstep - p_realtime| = %.2f mm over 21 s; steady push force %.3f N vs %.3f N\n",
              worst * 1e3, fa, fb);
  EXPECT_GT((position_at(a, 12.0) - position_at(a, 0.0)).norm(), 0.3);  // it did fly to the wall
  EXPECT_LT(worst_approach, 2e-3);
  EXPECT_LT(worst, 8e-3);
  EXPECT_NEAR(fa, 6.0, 0.3);  // the operator's 6 N push, felt: rate control balances it
  EXPECT_NEAR(fb, fa, 0.03 * fa);
  std::filesystem::remove_all(dir);
}

// A device that renders no force (a SpaceMouse) runs the station unilaterally: the core the
// node steps has interaction feedback off, and a faulty reading disarms it (hold references).
class Unilateral final : public devices::HapticDevice {
 public:
  bool ok = true;
  devices::HandleReading read(double) override {
    devices::HandleReading r;
    r.ok = ok;
    return r;
  }
  void write(double, const devices::Wrench& tau) override { last_written = tau; }
  devices::DeviceButton button(double) override { return devices::DeviceButton::kArm; }
  devices::DeviceReport report() const override { return {"test", false, {}, 0}; }
  devices::Wrench last_written = devices::Wrench::Constant(1.0);
};

TEST(StationNodeDevices, AForcelessDeviceRunsUnilaterallyAndAFaultSendsHold) {
  auto owned = std::make_unique<Unilateral>();
  Unilateral* device = owned.get();
  StationSetup s = load_station(deployed_config("station", {{"t.yaml", "haptic: {simulated: {scenario: " +
                                                                         source("tests/integration/scenarios/push_short.yaml") + "}}\n"}}),
                                {});
  ASSERT_TRUE(s.config.core.feedback.interaction_enabled);  // the deployed file has it on
  runtime::ReceivePath<msgs::Feedback, safety::FeedbackLimits> fb(1, {}, s.config.receive_timing);
  runtime::ReceivePath<msgs::VehicleState, safety::StateLimits> st(1, {}, s.config.receive_timing);
  std::int64_t now = 0;
  LockstepLink<msgs::Reference> out(link::ImpairmentConfig{}, now);
  StationNode node(s.config, std::move(owned), {&fb, &st, &out});
  EXPECT_FALSE(node.core().params().feedback.interaction_enabled);
  msgs::VehicleState vs;
  vs.header = {1, 1, 0};
  st.receive(vs, 9, now);
  node.cycle(now += 1'000'000);  // the arm request: it arms on the vehicle's echo of this reference
  const msgs::Reference sent = node.last_output().reference;
  msgs::Feedback echo;
  echo.header = {1, 1, now};
  echo.echo_sequence = sent.header.sequence_number;
  echo.echo_stamp_ns = sent.header.stamp_ns;
  fb.receive(echo, 9, now);
  node.cycle(now += 1'000'000);
  EXPECT_EQ(node.last_output().mode, msgs::Mode::kTrack) << "armed on the device's button";
  device->ok = false;
  node.cycle(now += 1'000'000);
  EXPECT_EQ(node.last_output().mode, msgs::Mode::kHold) << "a faulty reading disarms";
  EXPECT_EQ(device->last_written, devices::Wrench::Zero()) << "and nothing is rendered";
  EXPECT_EQ(node.summary({}, 1).device_faults, 1u);
  EXPECT_EQ(node.take_notice(), "station: device fault: sending hold, feedback off");
  EXPECT_EQ(node.take_notice(), "");  // once per change
}

}  // namespace
}  // namespace teleop::service
