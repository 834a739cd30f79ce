// Link outages of 150 ms and 5 s, injected by the services' own link layer (test configs
// with link.impair.<stream>.outages), in both directions of one session:
//  * station -> vehicle (reference), in free flight with the handle held forward: the
//    vehicle holds within reference_timeout + one period of the last valid reference, the
//    held reference stays put, and the re-arm after the outage re-anchors at the vehicle's
//    pose (vehicle/reference_pose_W continuous at the switch back to track);
//  * vehicle -> station (feedback), while pushing on the board: the station's rendered
//    interaction feedback ramps (not steps) to zero within feedback.timeout of the last
//    Feedback and stays zero until feedback comes back.
#include <algorithm>
#include <cstdio>
#include <thread>

#include "fault_support.hpp"
#include "summary.hpp"

namespace teleop::fault {
namespace {

using namespace std::chrono_literals;

struct OutageCase {
  const char* name;
  double duration_s;      // of both outages
  double reference_at_s;  // outage start, from the first reference offered to the matched vehicle
  double feedback_at_s;   // from the first feedback offered to the matched station
  double run_s;           // about the run's length; the services' caps are 5-6 s longer
  std::uint32_t domain;
  const char* station_vendor;
  const char* vehicle_vendor;
};

class LinkOutage : public ::testing::TestWithParam<OutageCase> {};

TEST_P(LinkOutage, VehicleHoldsStationFadesReArmWithoutJump) {
  const OutageCase& c = GetParam();
  const TestDir test_dir(std::string("fault-") + c.name);
  const std::string& dir = test_dir.path();
  // Caps (run_s + 5 / + 6 s): the test stops both once the feedback outage is over (below).
  ServiceRun vehicle_run = fault_run(c.vehicle_vendor, c.domain, c.run_s + 6.0, dir, "vehicle");
  vehicle_run.config = config_with(Service::kVehicle, dir, "vehicle.yaml",
                                   outage_yaml("feedback", c.feedback_at_s, c.duration_s));
  ServiceRun station_run = fault_run(c.station_vendor, c.domain, c.run_s + 5.0, dir, "station");
  station_run.config = config_with(Service::kStation, dir, "station.yaml",
                                   outage_yaml("reference", c.reference_at_s, c.duration_s));

  const std::int64_t t_start = monotonic_ns();
  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  // The outages count from the first sample of each stream (the link schedule's start), so
  // the run ends at an event, not at a time from the start: the feedback outage's end (from
  // the first Feedback the station received) plus 0.5 s of feedback again for the fade check.
  const auto any = [](const msgs::Feedback&) { return true; };
  const std::int64_t t_first_fb =
      integration::wait_logged<msgs::Feedback>(station_run.log, "teleop/v1/feedback/received", any, integration::kArmBound);
  ASSERT_GE(t_first_fb, 0) << "no Feedback reached the station\n" << station->output() << vehicle->output();
  const std::int64_t t_back = t_first_fb + static_cast<std::int64_t>((c.feedback_at_s + c.duration_s + 0.5) * 1e9);
  // No reads of the growing recording meanwhile (~10 ms of CPU per MB, beside 1 kHz loops).
  std::this_thread::sleep_for(std::chrono::nanoseconds(std::max<std::int64_t>(0, t_back - monotonic_ns())));
  EXPECT_GE(integration::wait_logged<msgs::Feedback>(station_run.log, "teleop/v1/feedback/received", any, 10s, t_back), 0)
      << "no Feedback after the feedback outage\n" << station->output();
  ASSERT_EQ(station->stop(), 0) << station->output();
  ASSERT_EQ(vehicle->stop(), 0) << vehicle->output();

  // The link layer really took the streams down for the configured time.
  const auto ref_link = service::read_station_summary(station_run.summary).link_reference;
  const auto fb_link = service::read_vehicle_summary(vehicle_run.summary).link_feedback;
  std::printf("[figures] %s: link dropped_outage reference=%llu feedback=%llu (1 kHz x %.3f s = %.0f)\n", c.name,
              static_cast<unsigned long long>(ref_link.dropped_outage),
              static_cast<unsigned long long>(fb_link.dropped_outage), c.duration_s, c.duration_s * 1000);
  // At most one sample per 1 kHz cycle of the outage; fewer when the sender's loop stalled
  // (it skips missed cycles), so only a loose lower bound.
  for (const double dropped : {static_cast<double>(ref_link.dropped_outage), static_cast<double>(fb_link.dropped_outage)}) {
    EXPECT_LE(dropped, c.duration_s * 1000 + 5);
    EXPECT_GE(dropped, c.duration_s * 1000 * 0.5);
  }
  EXPECT_EQ(ref_link.dropped_loss, 0u);

  // --- reference outage, vehicle side ---
  Recording vlog(vehicle_run.log);
  const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& ref_pose = vlog.channel<Pose>("vehicle/reference_pose_W");
  const auto& received = vlog.channel<msgs::Reference>("teleop/v1/reference/received");
  vlog.read();
  ASSERT_EQ(mode.size(), ref_pose.size());
  // Searched from shortly before the configured start, counted from the origin of the station
  // link layer's schedule (its summary: the first reference offered once the writer matched; the
  // vehicle's reader may take the first ones later, while its discovery completes), so an
  // earlier stall cannot be taken for it.
  ASSERT_GE(ref_link.schedule_start_ns, 0) << "the station's outage schedule never started";
  const auto gap_at = find_gap(received, static_cast<std::int64_t>(c.duration_s * 0.9e9),
                               ref_link.schedule_start_ns + static_cast<std::int64_t>((c.reference_at_s - 0.2) * 1e9));
  ASSERT_GT(gap_at, 0u) << "no gap of the outage's length in the received references";
  std::printf("[figures] %s: first reference received %.1f ms after the station's schedule start\n", c.name,
              (received.front().log_ns - ref_link.schedule_start_ns) * 1e-6);
  const std::int64_t t_last_ref = received[gap_at - 1].log_ns;
  const double gap_ms = (received[gap_at].log_ns - t_last_ref) * 1e-6;
  std::printf("[figures] %s: reference gap at the vehicle %.1f ms, from %.3f s after the start\n", c.name, gap_ms,
              (t_last_ref - t_start) * 1e-9);
  EXPECT_LT(gap_ms, c.duration_s * 1e3 * 1.1 + 300) << "the outage lasted far longer than configured";
  ASSERT_EQ(received[gap_at - 1].value.mode, msgs::Mode::kTrack) << "not tracking when the link went down";

  const std::size_t hold_at = find_switch(mode, kTrack, kHold, t_last_ref);
  ASSERT_GT(hold_at, 0u) << "the vehicle never held after the outage began\n" << vehicle->output();
  const HoldFigures h = hold_figures(mode, received, hold_at);
  const std::uint32_t old_anchor = mode[hold_at - 1].value.anchor_id;
  std::printf("[figures] %s: vehicle hold %.3f ms after the last valid reference (last track tick at %.3f ms, "
              "tick gap %.3f ms)\n",
              c.name, h.hold_latency_ns * 1e-6, h.last_track_age_ns * 1e-6, h.tick_gap_ns * 1e-6);
  EXPECT_EQ(h.last_ref_ns, t_last_ref) << "the hold was not caused by the outage";
  EXPECT_LE(h.last_track_age_ns, kReferenceTimeoutNs) << "a tick saw a stale reference and kept tracking";
  EXPECT_LE(h.hold_latency_ns, integration::watchdog_bound_ns(kReferenceTimeoutNs, kPeriodNs, h.tick_gap_ns))
      << "tick gap " << h.tick_gap_ns * 1e-6 << " ms";

  const std::size_t rearm_at = find_switch(mode, kHold, kTrack, 0, hold_at);
  ASSERT_GT(rearm_at, 0u) << "no re-arm after the outage\n" << station->output() << vehicle->output();
  EXPECT_GE(mode[rearm_at].log_ns, received[gap_at].log_ns) << "re-armed during the outage";
  EXPECT_GT(mode[rearm_at].value.anchor_id, old_anchor) << "re-arm without a new anchor";
  const RearmFigures r = rearm_figures(ref_pose, hold_at, rearm_at);
  std::size_t tracked_after = 0;
  for (std::size_t i = rearm_at; i < mode.size(); ++i) tracked_after += mode[i].value.mode == kTrack;
  std::printf("[figures] %s: re-arm %.0f ms after the link came back, anchor %u -> %u, reference jump %.3f mm / "
              "%.4f deg (max %.3f mm over 10 ms), held reference drift %.2e m, %zu track cycles after\n",
              c.name, (mode[rearm_at].log_ns - received[gap_at].log_ns) * 1e-6, old_anchor,
              mode[rearm_at].value.anchor_id, r.jump_m * 1e3, r.jump_deg, r.jump10_m * 1e3,
              r.drift_while_holding_m, tracked_after);
  EXPECT_LT(r.drift_while_holding_m, 1e-9) << "the held reference moved";
  EXPECT_LT(r.jump_m, 0.01) << "the reference jumped at the re-arm";
  EXPECT_LT(r.jump_deg, 1.0);
  EXPECT_LT(r.jump10_m, 0.01) << "the reference was not anchored at the held pose";
  EXPECT_GT(tracked_after, 500u) << "the re-armed vehicle did not keep tracking";

  // --- feedback outage, station side ---
  Recording slog(station_run.log);
  const auto& feedback = slog.channel<msgs::Feedback>("teleop/v1/feedback/received");
  const auto& interaction = slog.channel<Wrench>("station/feedback_interaction_M");
  slog.read();
  ASSERT_GE(fb_link.schedule_start_ns, 0) << "the vehicle's outage schedule never started";
  const auto fb_gap = find_gap(feedback, static_cast<std::int64_t>(c.duration_s * 0.9e9),
                               fb_link.schedule_start_ns + static_cast<std::int64_t>((c.feedback_at_s - 0.2) * 1e9));
  ASSERT_GT(fb_gap, 0u) << "no gap of the outage's length in the received feedback";
  const std::int64_t t_last_fb = feedback[fb_gap - 1].log_ns;
  ASSERT_TRUE(feedback[fb_gap - 1].value.in_contact) << "not in contact when the feedback stopped: proves nothing";
  const FadeFigures f = fade_figures(interaction, t_last_fb, feedback[fb_gap].log_ns);
  std::printf("[figures] %s: feedback gap %.1f ms from %.3f s; interaction %.2f N -> 0 at %.3f ms after the last "
              "Feedback (ramp: %s, monotone: %s), max %.2e N until feedback returned\n",
              c.name, (feedback[fb_gap].log_ns - t_last_fb) * 1e-6, (t_last_fb - t_start) * 1e-9, f.before_N,
              f.zero_after_ns * 1e-6, f.gradual ? "yes" : "no", f.monotone ? "yes" : "no", f.after_max_N);
  EXPECT_GT(f.before_N, 1.0) << "nothing was rendered before the loss: the test proves nothing";
  ASSERT_GE(f.zero_after_ns, 0) << "the interaction feedback never went to zero";
  EXPECT_GE(f.zero_after_ns, kFeedbackTimeoutNs - 5 * kMs) << "zero before the timeout: not a ramp";
  EXPECT_LE(f.zero_after_ns, integration::watchdog_bound_ns(kFeedbackTimeoutNs, kPeriodNs, f.tick_gap_ns))
      << "tick gap " << f.tick_gap_ns * 1e-6 << " ms";
  expect_ramp(f, c.name);
  EXPECT_TRUE(f.monotone) << "the feedback grew while fading";
  EXPECT_EQ(f.after_max_N, 0.0) << "interaction feedback without fresh Feedback";
}

// Both outages in one session. 150 ms: reference at 2.5 s (moving towards the board),
// feedback at 7 s (pushing). 5 s: reference 2.5-7.5 s, feedback 11-16 s.
INSTANTIATE_TEST_SUITE_P(Outages, LinkOutage,
                         ::testing::Values(OutageCase{"outage_150ms", 0.15, 2.5, 7.0, 9.0, 20, "cyclonedds",
                                                      "fastdds"},
                                           OutageCase{"outage_5s", 5.0, 2.5, 11.0, 17.0, 21, "fastdds",
                                                      "cyclonedds"}),
                         [](const ::testing::TestParamInfo<OutageCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace teleop::fault
