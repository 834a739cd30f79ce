// kill -9 of either service, then a restart (a new process: new DDS participant, new writers,
// sequence numbers from 1 again). The surviving peer must notice through its own watchdog,
// not the DDS lease (10-20 s): the vehicle holds, the station's interaction feedback is zero,
// both within 200 ms of the kill, measured on the logs' shared monotonic clock. The restarted
// service must be discovered and the pair must re-arm with a new anchor, without a jump in
// the reference the vehicle tracks.
#include <signal.h>

#include <cstdio>
#include <thread>

#include "fault_support.hpp"
#include "summary.hpp"

namespace teleop::fault {
namespace {

using namespace std::chrono_literals;

TEST(KillRestart, Station) {
  const TestDir test_dir("fault-kill-station");
  const std::string& dir = test_dir.path();
  const ServiceRun vehicle_run = fault_run("cyclonedds", 22, 40, dir, "vehicle");
  const ServiceRun station_run = fault_run("fastdds", 22, 30, dir, "station1");
  const ServiceRun restart_run = fault_run("fastdds", 22, 4, dir, "station2", false);

  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  // Kill once the vehicle tracks the station (armed, moving towards the board).
  ASSERT_GE(integration::wait_logged<ModeSignal>(vehicle_run.log, "vehicle/mode",
                                                 [](const ModeSignal& m) { return m.mode == kTrack; },
                                                 integration::kArmBound),
            0)
      << "the vehicle never tracked\n" << vehicle->output() << station->output();
  ASSERT_TRUE(station->running()) << station->output();
  const std::int64_t t_kill = monotonic_ns();
  station->signal(SIGKILL);
  EXPECT_EQ(station->wait(2000ms), 128 + SIGKILL);
  std::this_thread::sleep_for(700ms);  // the stimulus: 0.7 s without a station, then a new one
  const std::int64_t t_restart = monotonic_ns();
  auto restarted = integration::start(Service::kStation, restart_run);
  EXPECT_EQ(restarted->wait(20s), 0) << restarted->output();
  ASSERT_EQ(vehicle->stop(), 0) << vehicle->output();
  EXPECT_GE(service::read_station_summary(restart_run.summary).arms, 1u) << restarted->output();

  Recording vlog(vehicle_run.log);
  const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& ref_pose = vlog.channel<Pose>("vehicle/reference_pose_W");
  const auto& received = vlog.channel<msgs::Reference>("teleop/v1/reference/received");
  vlog.read();
  ASSERT_EQ(mode.size(), ref_pose.size());
  const std::size_t hold_at = find_switch(mode, kTrack, kHold, t_kill - 5 * kMs);
  ASSERT_GT(hold_at, 0u) << "the vehicle did not hold after the kill\n" << vehicle->output();
  ASSERT_EQ(find_switch(mode, kTrack, kHold, 0), hold_at) << "the vehicle held before the kill";
  const HoldFigures h = hold_figures(mode, received, hold_at);
  std::printf("[figures] station kill -9: vehicle hold %.1f ms after the kill, %.3f ms after the last valid "
              "reference (last track tick at %.3f ms, tick gap %.3f ms)\n",
              (mode[hold_at].log_ns - t_kill) * 1e-6, h.hold_latency_ns * 1e-6, h.last_track_age_ns * 1e-6,
              h.tick_gap_ns * 1e-6);
  EXPECT_LT(h.last_ref_ns, t_kill + 20 * kMs) << "references after the kill?";
  EXPECT_LE(mode[hold_at].log_ns - t_kill, kPeerLossBoundNs);
  EXPECT_LE(h.last_track_age_ns, kReferenceTimeoutNs);
  EXPECT_LE(h.hold_latency_ns, integration::watchdog_bound_ns(kReferenceTimeoutNs, kPeriodNs, h.tick_gap_ns));

  const std::size_t rearm_at = find_switch(mode, kHold, kTrack, t_restart, hold_at);
  ASSERT_GT(rearm_at, 0u) << "the restarted station did not re-arm the vehicle\n" << restarted->output();
  const RearmFigures r = rearm_figures(ref_pose, hold_at, rearm_at);
  std::size_t tracked_after = 0;
  for (std::size_t i = rearm_at; i < mode.size(); ++i) tracked_after += mode[i].value.mode == kTrack;
  std::printf("[figures] station restart: re-armed %.0f ms after the restart, anchor %u -> %u, jump %.3f mm / "
              "%.4f deg (max %.3f mm over 10 ms), %zu track cycles after\n",
              (mode[rearm_at].log_ns - t_restart) * 1e-6, mode[hold_at - 1].value.anchor_id,
              mode[rearm_at].value.anchor_id, r.jump_m * 1e3, r.jump_deg, r.jump10_m * 1e3, tracked_after);
  EXPECT_GT(mode[rearm_at].value.anchor_id, mode[hold_at - 1].value.anchor_id);
  EXPECT_LT(r.drift_while_holding_m, 1e-9);
  EXPECT_LT(r.jump_m, 0.01);
  EXPECT_LT(r.jump_deg, 1.0);
  EXPECT_LT(r.jump10_m, 0.01);
  EXPECT_GT(tracked_after, 1000u);
  // The new writer numbers from 1 again and takes the session over: the old one is silent
  // (safety::WriterSession), so nothing of it is refused.
  const auto vs = service::read_vehicle_summary(vehicle_run.summary);
  EXPECT_EQ(vs.reference.rejected_invalid(), 0u) << vehicle->output();
  EXPECT_EQ(vs.reference.writer_sessions, 2u) << "the old and the restarted station";
}

TEST(KillRestart, Vehicle) {
  const TestDir test_dir("fault-kill-vehicle");
  const std::string& dir = test_dir.path();
  const ServiceRun station_run = fault_run("cyclonedds", 23, 13, dir, "station");
  const ServiceRun vehicle_run = fault_run("fastdds", 23, 30, dir, "vehicle1", false);
  const ServiceRun restart_run = fault_run("fastdds", 23, 8, dir, "vehicle2");

  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  // Pushing on the board: a point in the operator's script (push_early.yaml, whose clock
  // starts at the first arming): the 6 N push from 3.5 s with its 0.5 s ramp, contact at ~3 s;
  // the first in-contact Feedback is the impact, not yet the steady push, so the kill waits
  // for a Feedback in contact received at >= 5 s of the script.
  const integration::ScenarioPoint pushing = integration::wait_scenario_feedback(
      station_run.log, station_run.vehicle_id, 5.0, [](const msgs::Feedback& f) { return f.in_contact; });
  ASSERT_EQ(pushing.failure, "") << station->output() << vehicle->output();
  ASSERT_TRUE(vehicle->running()) << vehicle->output();
  const std::int64_t t_kill = monotonic_ns();
  vehicle->signal(SIGKILL);
  EXPECT_EQ(vehicle->wait(2000ms), 128 + SIGKILL);
  std::this_thread::sleep_for(500ms);  // the stimulus: 0.5 s without a vehicle, then a new one
  const std::int64_t t_restart = monotonic_ns();
  auto restarted = integration::start(Service::kVehicle, restart_run);
  EXPECT_EQ(station->wait(20s), 0) << station->output();
  EXPECT_EQ(restarted->wait(10s), 0) << restarted->output();

  Recording slog(station_run.log);
  const auto& feedback = slog.channel<msgs::Feedback>("teleop/v1/feedback/received");
  const auto& interaction = slog.channel<Wrench>("station/feedback_interaction_M");
  const auto& smode = slog.channel<ModeSignal>("station/mode");
  slog.read();
  const auto* last_fb = last_at_or_before(feedback, t_kill + 20 * kMs);
  ASSERT_NE(last_fb, nullptr);
  ASSERT_TRUE(last_fb->value.in_contact) << "not in contact at the kill: the fade proves nothing";
  std::int64_t t_next_fb = std::numeric_limits<std::int64_t>::max();
  for (const auto& fb : feedback)
    if (fb.log_ns > last_fb->log_ns) {
      t_next_fb = fb.log_ns;
      break;
    }
  ASSERT_GT(t_next_fb, t_restart) << "feedback between the kill and the restart";
  const FadeFigures f = fade_figures(interaction, last_fb->log_ns, t_next_fb);
  std::printf("[figures] vehicle kill -9: interaction %.2f N -> 0 at %.1f ms after the kill, %.3f ms after the "
              "last Feedback (ramp: %s), max %.2e N until the restarted vehicle's feedback\n",
              f.before_N, (last_fb->log_ns + f.zero_after_ns - t_kill) * 1e-6, f.zero_after_ns * 1e-6,
              f.gradual ? "yes" : "no", f.after_max_N);
  EXPECT_GT(f.before_N, 1.0);
  ASSERT_GE(f.zero_after_ns, 0) << "the interaction feedback never went to zero";
  EXPECT_LE(last_fb->log_ns + f.zero_after_ns - t_kill, kPeerLossBoundNs);
  EXPECT_LE(f.zero_after_ns, integration::watchdog_bound_ns(kFeedbackTimeoutNs, kPeriodNs, f.tick_gap_ns));
  expect_ramp(f, "vehicle kill");
  EXPECT_EQ(f.after_max_N, 0.0);
  ASSERT_NE(t_next_fb, std::numeric_limits<std::int64_t>::max()) << "no feedback from the restarted vehicle";
  std::printf("[figures] vehicle restart: first feedback %.0f ms after the restart\n",
              (t_next_fb - t_restart) * 1e-6);

  // The station's view: armed on the old anchor, disarmed when the new vehicle reports hold,
  // armed again with a newer anchor.
  const auto* at_kill = last_at_or_before(smode, t_kill);
  ASSERT_NE(at_kill, nullptr);
  EXPECT_EQ(at_kill->value.mode, kTrack);
  const std::uint32_t old_anchor = at_kill->value.anchor_id;

  Recording vlog(restart_run.log);
  const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& ref_pose = vlog.channel<Pose>("vehicle/reference_pose_W");
  const auto& pose = vlog.channel<Pose>("vehicle/pose_W");
  vlog.read();
  ASSERT_EQ(mode.size(), ref_pose.size());
  ASSERT_FALSE(mode.empty());
  // The new vehicle starts in hold where it stands; the first track cycle may be its very first
  // cycle (a reference already waiting), so the held pose is its measured start pose then.
  std::size_t arm_at = 0;
  while (arm_at < mode.size() && mode[arm_at].value.mode != kTrack) ++arm_at;
  ASSERT_LT(arm_at, mode.size()) << "the restarted vehicle was never armed\n" << station->output()
                                 << restarted->output();
  const Pose& held = arm_at > 0 ? ref_pose[arm_at - 1].value : pose.front().value;
  const double jump_m = (position(ref_pose[arm_at].value) - position(held)).norm();
  double jump10_m = 0;
  for (std::size_t i = arm_at; i < ref_pose.size() && ref_pose[i].log_ns < ref_pose[arm_at].log_ns + 10 * kMs; ++i)
    jump10_m = std::max(jump10_m, (position(ref_pose[i].value) - position(held)).norm());
  std::size_t tracked_after = 0;
  for (std::size_t i = arm_at; i < mode.size(); ++i) tracked_after += mode[i].value.mode == kTrack;
  std::printf("[figures] vehicle restart: armed %.0f ms after the restart (cycle %zu of its log), anchor %u -> %u, "
              "reference jump %.3f mm from its held pose (max %.3f mm over 10 ms), %zu track cycles\n",
              (mode[arm_at].log_ns - t_restart) * 1e-6, arm_at, old_anchor, mode[arm_at].value.anchor_id,
              jump_m * 1e3, jump10_m * 1e3, tracked_after);
  EXPECT_GT(mode[arm_at].value.anchor_id, old_anchor)
      << "the restarted vehicle took the dead vehicle's session (its anchor and reference)";
  EXPECT_LT(jump_m, 0.01) << "the restarted vehicle's reference jumped at arming";
  EXPECT_LT(jump10_m, 0.01);
  EXPECT_GT(tracked_after, 1000u);
  // The station's streams changed writer once each, without refusing the restarted vehicle.
  const auto ss = service::read_station_summary(station_run.summary);
  EXPECT_EQ(ss.feedback.writer_sessions, 2u) << station->output();
  EXPECT_EQ(ss.state.writer_sessions, 2u) << station->output();
  EXPECT_EQ(ss.feedback.rejected(safety::Verdict::kForeignWriter), 0u) << "feedback";
  EXPECT_EQ(ss.state.rejected(safety::Verdict::kForeignWriter), 0u) << "state";
}

}  // namespace
}  // namespace teleop::fault
