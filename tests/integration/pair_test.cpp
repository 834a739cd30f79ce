// Acceptance 1: station and vehicle as two processes over real DDS (loopback), for every
// vendor pair, running the push-and-slide task (scenarios/push_short.yaml: the paper's
// world, approach sped up). The vehicle must arm and track for the whole run, reach the
// board, and in the steady pure-push window press on it with the operator's push (6 N,
// within 10 %): under rate control the handle returns to idle in steady contact, so the
// human's push is what the contact force settles to. No sample may be rejected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "summary.hpp"

namespace teleop::integration {
namespace {

using namespace std::chrono_literals;
using log::signals::ModeSignal;
using log::signals::Wrench;

struct Pair {
  std::string station_vendor, vehicle_vendor;
  std::uint32_t domain;
};

std::string name_of(const ::testing::TestParamInfo<Pair>& info) {
  return "station_" + info.param.station_vendor + "_vehicle_" + info.param.vehicle_vendor;
}

constexpr double kPushN = 6.0;  // scenarios/push_short.yaml, pure push 6..17 s
// Steady pure-push window [s of the scenario clock]: the push starts at 6 s, the felt force
// rings for ~6 s (lightly damped handle, see the scenario); the slide starts at 17 s.
constexpr double kWindowStartS = 13.0, kWindowEndS = 16.8;

void PrintTo(const Pair& p, std::ostream* os) {
  *os << "station " << p.station_vendor << ", vehicle " << p.vehicle_vendor << ", domain " << p.domain;
}

class PushAndSlide : public ::testing::TestWithParam<Pair> {};

// One run of the pair, and what the logs say about it.
struct PairRun {
  int station_rc = -1, vehicle_rc = -1;
  double run_s = 0;
  std::string station_out, vehicle_out;
  std::string station_log, vehicle_log;
  service::StationSummary station;  // the services' typed exit summaries (--summary)
  service::VehicleSummary vehicle;
};

PairRun run_pair(const Pair& p, const std::string& dir) {
  PairRun r;
  const std::string scenario = scenario_path("push_short.yaml");
  // 60 s: a safety cap only, the test stops the vehicle; the station exits 1 s after the scenario.
  const ServiceRun vehicle_run = service_run(p.vehicle_vendor, p.domain, scenario, 60, dir, "vehicle");
  const ServiceRun station_run = service_run(p.station_vendor, p.domain, scenario, 0, dir, "station");
  r.vehicle_log = vehicle_run.log;
  r.station_log = station_run.log;

  const auto t0 = std::chrono::steady_clock::now();
  auto vehicle = start(Service::kVehicle, vehicle_run);
  auto station = start(Service::kStation, station_run);
  r.station_rc = station->wait(45s);
  r.vehicle_rc = vehicle->stop();
  r.run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.station_out = station->output();
  r.vehicle_out = vehicle->output();
  if (r.station_rc == 0) r.station = service::read_station_summary(station_run.summary);
  if (r.vehicle_rc == 0) r.vehicle = service::read_vehicle_summary(vehicle_run.summary);
  return r;
}

TEST_P(PushAndSlide, ArmsReachesContactAndPushesWithTheOperatorsForce) {
  const Pair& p = GetParam();
  // A process descheduled for > 100 ms (the 2-core CI machine under load) makes the vehicle
  // hold and re-anchor -- correct, and checked below -- but a re-anchor during the push
  // restarts the force transient. Such a run says nothing about the force; it is run once
  // more, and the second run is asserted whatever happens.
  for (int attempt = 1;; ++attempt) {
    const TestDir dir("integ-pair");
    const PairRun run = run_pair(p, dir);
    ASSERT_EQ(run.station_rc, 0) << "station did not finish the scenario by itself:\n" << run.station_out;
    ASSERT_EQ(run.vehicle_rc, 0) << "vehicle did not stop cleanly on SIGTERM:\n" << run.vehicle_out;

    Recording station_log(run.station_log), vehicle_log(run.vehicle_log);
    const auto& station_mode = station_log.channel<ModeSignal>("station/mode");
    const auto& feedback = station_log.channel<msgs::Feedback>("teleop/v1/feedback/received");
    const auto& vehicle_mode = vehicle_log.channel<ModeSignal>("vehicle/mode");
    const auto& contact = vehicle_log.channel<Wrench>("vehicle/wrench_ext_S");
    const auto& received = vehicle_log.channel<msgs::Reference>("teleop/v1/reference/received");
    station_log.read();
    vehicle_log.read();
    const std::int64_t t_arm = first_track_ns(station_mode);
    ASSERT_GE(t_arm, 0) << "the station never armed\n" << run.station_out;
    const std::int64_t t_station_end = station_mode.back().log_ns;
    const std::int64_t t_vehicle_track = first_track_ns(vehicle_mode);
    ASSERT_GE(t_vehicle_track, 0) << "the vehicle never tracked\n" << run.vehicle_out;
    const std::int64_t w0 = t_arm + static_cast<std::int64_t>(kWindowStartS * 1e9);
    const std::int64_t w1 = t_arm + static_cast<std::int64_t>(kWindowEndS * 1e9);
    const TrackReport track = track_report(vehicle_mode, received, t_vehicle_track, t_station_end);
    const TrackReport until_window = track_report(vehicle_mode, received, t_vehicle_track, w1);
    if (until_window.watchdog_holds > 0 && attempt == 1) {
      std::printf("[figures] %s: attempt 1 disturbed (%d watchdog holds, max reference gap %.1f ms): "
                  "running once more\n",
                  name_of({p, 0}).c_str(), until_window.watchdog_holds, until_window.max_reference_gap_ms);
      continue;
    }

    // Zero rejects in all three streams, and each one actually flowed. A late sample
    // (safety::LateFilter) is the backlog of a stall over the 100 ms watchdog, which the
    // vehicle then also sees as a reference gap; without such a gap none may be late.
    const runtime::InboxCounts& fb = run.station.feedback;
    const runtime::InboxCounts& st = run.station.state;
    const runtime::InboxCounts& ref = run.vehicle.reference;
    constexpr auto kLate = safety::Verdict::kLate;
    EXPECT_EQ(fb.rejected_invalid(), 0u) << run.station_out;
    EXPECT_EQ(st.rejected_invalid(), 0u) << run.station_out;
    EXPECT_EQ(ref.rejected_invalid(), 0u) << run.vehicle_out;
    if (track.max_reference_gap_ms <= 100.0) {
      EXPECT_EQ(fb.rejected(kLate) + st.rejected(kLate) + ref.rejected(kLate), 0u)
          << "late samples without a stall\n" << run.station_out << run.vehicle_out;
    }
    // The inbox queue only overflows if the loop does not drain it for many periods: a
    // stalled process, which the reference gap shows; otherwise no valid sample may be lost.
    if (track.max_reference_gap_ms < 50) {
      EXPECT_EQ(fb.queue_overflow, 0u) << run.station_out;
      EXPECT_EQ(st.queue_overflow, 0u) << run.station_out;
      EXPECT_EQ(ref.queue_overflow, 0u) << run.vehicle_out;
    }
    EXPECT_GT(ref.accepted(), 15000u) << run.vehicle_out;  // ~21 s of 1 kHz references
    EXPECT_GT(fb.accepted(), 15000u) << run.station_out;
    EXPECT_GT(st.accepted(), 700u) << run.station_out;  // 50 Hz
    EXPECT_EQ(ref.writer_sessions, 1u) << run.vehicle_out;

    // Armed: the vehicle tracked from its first track sample until the station's goodbye (a
    // hold reference when it exits), except where the watchdog had to hold it.
    EXPECT_EQ(track.unexplained_holds, 0) << "the vehicle left track with valid references arriving";
    EXPECT_EQ(track.commanded_holds, 0) << "the station disarmed during the scenario";
    EXPECT_GT(track.track_fraction(), 0.95) << track.hold << " hold samples";
    EXPECT_EQ(run.vehicle.reference_timeouts, static_cast<std::uint64_t>(track.watchdog_holds)) << run.vehicle_out;
    // The deployed rotational impedance (K_rot 40 N m/rad) lets the friction torque at the
    // tip (measured up to ~1.9 N m: mu 0.3, the 6 N push plus the slide's dynamics, 0.6 m rod)
    // turn the vehicle against its reference by <= 1.9 / 40 rad = 2.7 deg; 3.5 deg bound.
    EXPECT_LT(run.vehicle.max_attitude_error_in_contact_deg, 3.5) << run.vehicle_out;

    // Contact reached, and the steady push equals the operator's.
    bool touched = false;
    for (const auto& f : feedback) touched = touched || f.value.in_contact;
    EXPECT_TRUE(touched) << "the vehicle never reported contact";
    const double fx_vehicle =
        mean_over<Wrench>(contact, w0, w1, [](const Wrench& w) { return std::abs(w.wrench[0]); });
    const double fx_feedback = mean_over<msgs::Feedback>(
        feedback, w0, w1, [](const msgs::Feedback& f) { return std::abs(f.wrench_ext_S[0]); });
    const double err_vehicle = (fx_vehicle - kPushN) / kPushN, err_feedback = (fx_feedback - kPushN) / kPushN;
    std::printf("[figures] %s: attempt %d, run %.1f s, |f_x| vehicle %.3f N (%+.1f %%), feedback %.3f N "
                "(%+.1f %%), vehicle tracked %.1f ms after the station armed, %.2f %% of the run; watchdog "
                "holds %d (max reference gap %.1f ms)\n",
                name_of({p, 0}).c_str(), attempt, run.run_s, fx_vehicle, 100 * err_vehicle, fx_feedback,
                100 * err_feedback, (t_vehicle_track - t_arm) * 1e-6, 100 * track.track_fraction(),
                track.watchdog_holds, track.max_reference_gap_ms);
    EXPECT_NEAR(fx_vehicle, kPushN, 0.1 * kPushN) << "contact force (vehicle/wrench_ext_S)";
    EXPECT_NEAR(fx_feedback, kPushN, 0.1 * kPushN) << "contact force in the Feedback the station received";
    break;
  }
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, PushAndSlide,
                         ::testing::Values(Pair{"fastdds", "fastdds", 60}, Pair{"cyclonedds", "cyclonedds", 61},
                                           Pair{"fastdds", "cyclonedds", 62}, Pair{"cyclonedds", "fastdds", 63}),
                         name_of);

}  // namespace
}  // namespace teleop::integration
