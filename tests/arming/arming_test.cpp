// Arming on a two-way link, with real teleop-station / teleop-vehicle processes over real DDS
// and the station -> vehicle Reference stream taken down by the station's own link layer
// (link.impair.reference): the station has the vehicle's VehicleState and Feedback all along,
// so only the echo of its own references can tell it that the vehicle hears it.
//  * one-way for the whole run: the station never arms and says why (summary);
//  * one-way for the first 2.5 s of a 0.2 s round-trip link: it arms on the first echo, one
//    round trip (+ the bound below) after the first reference got through, never before, and
//    the command starts from rest although the operator's handle is deflected from the start.
// Results come from the typed exit summaries (--summary) and the recorded MCAP logs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "summary.hpp"

namespace teleop::integration {
namespace {

using namespace std::chrono_literals;
using log::signals::ModeSignal;
using log::signals::Pose;

constexpr std::uint8_t kTrack = 1;
constexpr double kPeriodS = 0.001;  // both loops run at 1 kHz
// deploy/config/station.yaml: rate_control.v_max [1/s] and rate_control.arm_ramp_s [s].
constexpr double kVMax = 1.0, kArmRampS = 0.5;

std::string scenario() { return testing::source_path("tests/arming/scenarios/deflect_at_arming.yaml"); }

// deploy/config/<service>.yaml with a `link:` section appended, written to dir/name.
std::string config_with_link(Service s, const std::string& dir, const std::string& name, const std::string& link) {
  const std::string base = testing::source_path(s == Service::kStation ? "deploy/config/station.yaml"
                                                                          : "deploy/config/vehicle.yaml");
  const std::string path = dir + "/" + name;
  write_text(path, read_text(base) + "\nlink:\n  impair:\n" + link);
  return path;
}

std::string stream(const std::string& name, double delay_s, const std::string& outages = "") {
  return "    " + name + ":\n      enabled: true\n      delay_s: " + std::to_string(delay_s) + "\n" +
         (outages.empty() ? "" : "      outages: [" + outages + "]\n");
}

struct Pair {
  service::StationSummary station;
  service::VehicleSummary vehicle;
  ServiceRun station_run, vehicle_run;
};

// Runs the pair to completion: the vehicle starts first and outlives the station by 1 s.
Pair run_pair(const std::string& dir, std::uint32_t domain, double station_s, const std::string& station_link,
              const std::string& vehicle_link) {
  Pair p;
  p.vehicle_run = service_run("cyclonedds", domain, scenario(), station_s + 1.0, dir, "vehicle");
  p.vehicle_run.world = testing::source_path("deploy/worlds/free_flight.yaml");
  p.station_run = service_run("fastdds", domain, scenario(), station_s, dir, "station");
  p.station_run.config = config_with_link(Service::kStation, dir, "station.yaml", station_link);
  if (!vehicle_link.empty()) p.vehicle_run.config = config_with_link(Service::kVehicle, dir, "vehicle.yaml", vehicle_link);
  auto vehicle = start(Service::kVehicle, p.vehicle_run);
  auto station = start(Service::kStation, p.station_run);
  // Budget: the run plus DDS start-up and log closing on a loaded 2-core machine.
  const auto budget = std::chrono::milliseconds(static_cast<int>((station_s + 20) * 1000));
  EXPECT_EQ(station->wait(budget), 0) << station->output();
  EXPECT_EQ(vehicle->wait(10s), 0) << vehicle->output();
  p.station = service::read_station_summary(p.station_run.summary);
  p.vehicle = service::read_vehicle_summary(p.vehicle_run.summary);
  return p;
}

TEST(Arming, OneWayLinkNeverArms) {
  const TestDir dir("arming-one-way");
  const Pair p = run_pair(dir.path(), 170, 3.0, stream("reference", 0.0, "{start_s: 0, duration_s: 1000}"), "");
  const service::StationSummary& s = p.station;
  // The proof matters: the vehicle -> station direction worked and the operator asked to arm.
  EXPECT_GT(s.state.accepted(), 50u) << "no VehicleState: this run proves nothing";
  EXPECT_GT(s.feedback.accepted(), 1000u);
  EXPECT_GE(s.arming.first_request_s, 0.0) << "the operator never asked to arm";
  EXPECT_GT(s.link_reference.dropped_outage, 1000u);
  EXPECT_EQ(s.link_reference.delivered, 0u);
  // Never armed, and the summary says why.
  EXPECT_EQ(s.arms, 0u);
  EXPECT_EQ(s.arming.first_arm_s, -1.0);
  EXPECT_EQ(s.arming.status, "waiting_for_echo");
  EXPECT_GT(s.arming.cycles_waiting_for_echo, 1000u);
  EXPECT_EQ(p.vehicle.reference.accepted(), 0u);
  EXPECT_FALSE(p.vehicle.tracking);
  // The log agrees: every reference the station sent was a hold.
  Recording slog(p.station_run.log);
  const auto& mode = slog.channel<ModeSignal>("station/mode");
  slog.read();
  ASSERT_GT(mode.size(), 1000u);
  for (const auto& m : mode) ASSERT_NE(m.value.mode, kTrack) << "armed on a one-way link";
}

// The largest |v_ref| sent in each cycle after the vehicle tracks must stay under the ramp:
// v_max * (largest |p_H| so far) * (time since the ramp began, t_ramp0) / arm_ramp_s.
struct RampCheck {
  double worst_excess = -1;  // largest |v_ref| - bound [m/s]
  double v_first_track = -1;
  std::size_t checked = 0;
};
RampCheck check_ramp(const std::vector<Stamped<msgs::Reference>>& sent, const std::vector<Stamped<Pose>>& handle,
                     std::int64_t t_ramp0) {
  RampCheck c;
  double p_max = 0;
  std::size_t h = 0;
  for (const auto& r : sent) {
    for (; h < handle.size() && handle[h].log_ns <= r.log_ns; ++h)
      p_max = std::max(p_max, std::hypot(handle[h].value.p[0], handle[h].value.p[1], handle[h].value.p[2]));
    if (r.value.mode != msgs::Mode::kTrack) continue;
    const double v = std::hypot(r.value.v_ref_Sref[0], r.value.v_ref_Sref[1], r.value.v_ref_Sref[2]);
    if (c.v_first_track < 0) c.v_first_track = v;
    const double gain = std::clamp((r.log_ns - t_ramp0) * 1e-9 / kArmRampS, 0.0, 1.0);
    c.worst_excess = std::max(c.worst_excess, v - kVMax * p_max * gain);
    ++c.checked;
  }
  return c;
}

TEST(Arming, ArmsWithinOneRoundTripOnceTheLinkClears) {
  const TestDir dir("arming-clears");
  const double one_way_s = 0.1, outage_s = 2.5;
  const Pair p = run_pair(dir.path(), 171, 5.0,
                          stream("reference", one_way_s, "{start_s: 0, duration_s: " + std::to_string(outage_s) + "}"),
                          stream("feedback", one_way_s) + stream("vehicle_state", one_way_s));
  // >= 1: a loop descheduled for > 100 ms on the loaded VM makes the vehicle hold on its
  // watchdog and the station re-arm (docs/control.md); the first arming is the one measured.
  ASSERT_GE(p.station.arms, 1u) << "status " << p.station.arming.status;
  ASSERT_GE(p.station.arming.first_track_s, 0.0) << "the vehicle never tracked";

  Recording vlog(p.vehicle_run.log);
  const auto& received = vlog.channel<msgs::Reference>("teleop/v1/reference/received");
  vlog.read();
  Recording slog(p.station_run.log);
  const auto& mode = slog.channel<ModeSignal>("station/mode");
  const auto& sent = slog.channel<msgs::Reference>("teleop/v1/reference/sent");
  const auto& handle = slog.channel<Pose>("station/handle_pose_M");
  const auto& rtt = slog.channel<log::signals::RoundTrip>("station/round_trip");
  slog.read();
  ASSERT_FALSE(received.empty());
  ASSERT_FALSE(mode.empty());
  // The link cleared when the first reference that got through was sent (its stamp is the
  // station's clock, CLOCK_MONOTONIC, the logs' clock).
  const std::int64_t t_clear = received.front().value.header.stamp_ns;
  const auto armed = std::find_if(mode.begin(), mode.end(), [](const auto& m) { return m.value.mode == kTrack; });
  ASSERT_NE(armed, mode.end());
  const double delay_s = (armed->log_ns - t_clear) * 1e-9;
  const double round_trip_s = 2 * one_way_s;  // configured
  // The round trip the link really had: the first echo's (rtt + the vehicle's hold time =
  // the arming reference's send -> its echo's receipt), on top of the configured delays the
  // link release threads' and loops' lateness on the loaded VM.
  ASSERT_FALSE(rtt.empty());
  const double measured_s = rtt.front().value.rtt_s + rtt.front().value.held_s;
  // Bound on top of the measured round trip: the station sees the echo on its next cycle
  // (1 period) plus its loop's wake-up lateness (p99.9 3.9 ms in these runs' summaries, 5 ms).
  const double bound_s = kPeriodS + 0.005;
  std::printf("[figures] armed %.1f ms after the link cleared; round trip configured %.0f ms, measured on the first "
              "echo %.1f ms (+ bound %.1f ms); vehicle tracking %.1f ms after arming; the station waited %llu cycles "
              "for the echo\n",
              delay_s * 1e3, round_trip_s * 1e3, measured_s * 1e3, bound_s * 1e3,
              (p.station.arming.first_track_s - p.station.arming.first_arm_s) * 1e3,
              static_cast<unsigned long long>(p.station.arming.cycles_waiting_for_echo));
  EXPECT_GE(delay_s, round_trip_s - 2 * kPeriodS) << "armed before an echo could have come back";
  EXPECT_GE(measured_s, round_trip_s - 2 * kPeriodS);
  EXPECT_LE(delay_s, measured_s + bound_s) << "did not arm on the first echo";
  EXPECT_GT(p.station.arming.cycles_waiting_for_echo, 1000u) << "the outage did not make it wait";

  // From rest: the handle is deflected from the first armed cycle, yet the command is zero
  // until the vehicle tracks and then follows the ramp.
  const std::int64_t t_track =
      mode.front().log_ns + static_cast<std::int64_t>(std::llround(p.station.arming.first_track_s * 1e9));
  // The ramp integrates the cycles' real dt from the cycle before the one that saw the vehicle
  // track (a late cycle adds its whole dt).
  const auto before = std::find_if(mode.rbegin(), mode.rend(), [&](const auto& m) { return m.log_ns < t_track; });
  ASSERT_NE(before, mode.rend());
  const RampCheck ramp = check_ramp(sent, handle, before->log_ns);
  std::printf("[figures] |v_ref| at the first track reference %.4f m/s; largest excess over the ramp %.2e m/s over "
              "%zu track references\n",
              ramp.v_first_track, ramp.worst_excess, ramp.checked);
  EXPECT_GT(ramp.checked, 1000u);
  EXPECT_EQ(ramp.v_first_track, 0.0);
  // 1e-9 m/s: the ramp is exact up to rounding of the recorded times.
  EXPECT_LE(ramp.worst_excess, 1e-9) << "the commanded speed stepped";
}

}  // namespace
}  // namespace teleop::integration
