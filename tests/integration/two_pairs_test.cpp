// Acceptance 3: two station/vehicle pairs (vehicle ids 1 and 2) on ONE DDS domain, four
// processes, vendors crossed. Topics are namespaced per vehicle (teleop/v<id>/...), so each
// vehicle only ever sees its own station's references: every received Reference carries its
// own vehicle_id, no wrong_vehicle verdict is counted anywhere, and both pairs arm and move.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "msgs/watchdog.hpp"
#include "summary.hpp"

namespace teleop::integration {
namespace {

using namespace std::chrono_literals;
using log::signals::ModeSignal;
using log::signals::Pose;

// 0.5 s of 1 kHz samples: the least a stream (or the vehicle's track) must show.
constexpr std::size_t kMinSamples = 500;

TEST(TwoPairsOneDomain, NoCrossTalkAndBothPairsMove) {
  const TestDir dir("integ-two-pairs");
  struct Side {
    ServiceRun station, vehicle;
    std::unique_ptr<ChildProcess> station_proc, vehicle_proc;
  };
  Side sides[2];
  for (std::uint32_t id = 1; id <= 2; ++id) {
    Side& s = sides[id - 1];
    const std::string tag = dir + "/v" + std::to_string(id);
    s.vehicle.vendor = id == 1 ? "fastdds" : "cyclonedds";
    s.vehicle.domain = 65;
    s.vehicle.vehicle_id = id;
    s.vehicle.scenario = scenario_path("push_short.yaml");
    s.vehicle.world = world_of(s.vehicle.scenario);
    s.vehicle.duration_s = 30;  // safety cap; stopped by the test
    s.vehicle.log = tag + "_vehicle.mcap";
    s.vehicle.output = tag + "_vehicle.out";
    s.vehicle.summary = tag + "_vehicle_summary.yaml";
    s.vehicle.ready = tag + "_vehicle_ready.yaml";
    s.station = s.vehicle;
    s.station.vendor = id == 1 ? "cyclonedds" : "fastdds";
    s.station.duration_s = 5;  // arming < 1.5 s, then > 3 s of the approach (~9 cm/s)
    s.station.log = tag + "_station.mcap";
    s.station.output = tag + "_station.out";
    s.station.summary = tag + "_station_summary.yaml";
    s.station.ready = tag + "_station_ready.yaml";
  }
  for (auto& s : sides) s.vehicle_proc = start(Service::kVehicle, s.vehicle);
  // The stations' 5 s start when the vehicles are up (their endpoints exist).
  for (auto& s : sides)
    ASSERT_EQ(testing::wait_up(s.vehicle.ready, "vehicle " + std::to_string(s.vehicle.vehicle_id),
                               testing::kDiscoveryBound, s.vehicle_proc.get()),
              "");
  for (auto& s : sides) s.station_proc = start(Service::kStation, s.station);
  // Each station up (its endpoints exist) within the discovery bound, or a message naming it
  // and what its threads wait in; then its 5 s run plus the exit (log closing) within 20 s.
  for (auto& s : sides)
    ASSERT_EQ(testing::wait_up(s.station.ready, "station " + std::to_string(s.station.vehicle_id),
                               testing::kDiscoveryBound, s.station_proc.get()),
              "")
        << s.station_proc->output();
  for (auto& s : sides)
    EXPECT_EQ(s.station_proc->wait(20s), 0) << s.station_proc->describe() << "\n" << s.station_proc->output();
  for (auto& s : sides) EXPECT_EQ(s.vehicle_proc->stop(), 0) << s.vehicle_proc->output();

  for (std::uint32_t id = 1; id <= 2; ++id) {
    SCOPED_TRACE("vehicle id " + std::to_string(id));
    Side& s = sides[id - 1];
    const std::string own = "teleop/v" + std::to_string(id);
    const std::string other = "teleop/v" + std::to_string(3 - id);
    const std::string station_out = s.station_proc->output(), vehicle_out = s.vehicle_proc->output();

    const auto vs = service::read_vehicle_summary(s.vehicle.summary);
    const auto ss = service::read_station_summary(s.station.summary);
    using safety::Verdict;
    EXPECT_EQ(vs.reference.rejected(Verdict::kWrongVehicle), 0u) << vehicle_out;
    EXPECT_EQ(ss.feedback.rejected(Verdict::kWrongVehicle), 0u) << station_out;
    EXPECT_EQ(ss.state.rejected(Verdict::kWrongVehicle), 0u) << station_out;
    EXPECT_EQ(vs.reference.rejected_invalid(), 0u) << vehicle_out;

    Recording vlog(s.vehicle.log), slog(s.station.log);
    const auto& received = vlog.channel<msgs::Reference>(own + "/reference/received");
    const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
    const auto& pose = vlog.channel<Pose>("vehicle/pose_W");
    const auto& feedback = slog.channel<msgs::Feedback>(own + "/feedback/received");
    const auto& states = slog.channel<msgs::VehicleState>(own + "/vehicle_state/received");
    vlog.read();
    slog.read();
    for (const auto& c : vlog.summary().channels) EXPECT_EQ(c.topic.rfind(other, 0), std::string::npos) << c.topic;
    for (const auto& c : slog.summary().channels) EXPECT_EQ(c.topic.rfind(other, 0), std::string::npos) << c.topic;

    // Every sample that reached a side is its own pair's, and enough reached it.
    std::size_t foreign = 0;
    for (const auto& r : received) foreign += r.value.header.vehicle_id != id;
    for (const auto& f : feedback) foreign += f.value.header.vehicle_id != id;
    for (const auto& v : states) foreign += v.value.header.vehicle_id != id;
    EXPECT_EQ(foreign, 0u);
    // Enough reached it for "all own" to mean something. Not a share of the 5000 cycles of
    // 5 s at 1 kHz: a starved loop skips its missed cycles (measured at load 14 plus a
    // competing process: 1127 station cycles in its 5 s, 1115 references received).
    EXPECT_GE(received.size(), kMinSamples) << ss.references_sent << " sent";
    EXPECT_GE(feedback.size(), kMinSamples) << vs.feedback_sent << " sent";
    // Late references are a stall's backlog (safety::LateFilter): only after a gap between
    // received references longer than the watchdog's limit.
    std::int64_t max_gap_ns = 0;
    for (std::size_t i = 1; i < received.size(); ++i)
      max_gap_ns = std::max(max_gap_ns, received[i].log_ns - received[i - 1].log_ns);
    if (max_gap_ns <= msgs::kWatchdogTimeoutNs) {
      EXPECT_EQ(vs.reference.rejected(Verdict::kLate), 0u) << vehicle_out;
    }

    // Armed and moving: tracks, and flies towards the board during the approach.
    const std::int64_t t_track = first_track_ns(mode);
    ASSERT_GE(t_track, 0) << "pair " << id << " never armed\n" << station_out << vehicle_out;
    std::size_t track = 0;
    for (const auto& m : mode) track += m.value.mode == 1;
    double x0 = NAN, x_max = -1e9;
    for (const auto& p : pose) {
      if (p.log_ns < t_track) continue;
      if (std::isnan(x0)) x0 = p.value.p[0];
      x_max = std::max(x_max, p.value.p[0]);
    }
    std::printf("[figures] two pairs, vehicle %u: %zu references received (all own), %zu track cycles, moved "
                "%.3f m along x\n",
                id, received.size(), track, x_max - x0);
    EXPECT_GE(track, kMinSamples);
    EXPECT_GT(x_max - x0, 0.05) << "pair " << id << " did not move";
  }
}

}  // namespace
}  // namespace teleop::integration
