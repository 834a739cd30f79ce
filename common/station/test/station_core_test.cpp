// StationCore: reference header and integration, arming on a two-way link (the echo),
// anchoring, the command from rest, vehicle-hold handling, feedback watchdog ramp, rendered
// wrench.

#include "station/station_core.hpp"

#include <gtest/gtest.h>

#include "two_way_link.hpp"

namespace teleop::station {
namespace {

using math::exp_so3;
using math::Vec3;
using testing::arm_two_way;
using testing::echo_of;

msgs::VehicleState vehicle_at(const Vec3& p, const Vec3& rotvec, msgs::Mode mode,
                              std::uint32_t anchor) {
  msgs::VehicleState vs;
  for (int i = 0; i < 3; ++i) vs.p_WS[i] = p[i];
  math::quat_to_wxyz(math::Quat(exp_so3(rotvec)), vs.q_WS);
  vs.p_WSref = vs.p_WS;  // settled: holding exactly where it is
  vs.q_WSref = vs.q_WS;
  vs.mode = mode;
  vs.anchor_id = anchor;
  return vs;
}

Vec3 p_of(const msgs::Reference& r) { return Vec3(r.p_WSref[0], r.p_WSref[1], r.p_WSref[2]); }

TEST(StationCore, DisarmedPublishesHoldWithFilledHeader) {
  StationParams params;
  params.vehicle_id = 7;
  StationCore core(params);
  StationInput in;
  std::uint64_t last_seq = 0;
  for (int i = 0; i < 5; ++i) {
    in.t = 1.0 + 0.001 * i;
    const StationOutput& out = core.step(in);
    EXPECT_EQ(out.reference.header.vehicle_id, 7u);
    EXPECT_GT(out.reference.header.sequence_number, last_seq);
    last_seq = out.reference.header.sequence_number;
    EXPECT_EQ(out.reference.header.stamp_ns, 1000000000 + 1000000 * i);
    EXPECT_EQ(out.reference.mode, msgs::Mode::kHold);
    EXPECT_EQ(out.mode, msgs::Mode::kHold);
  }
  EXPECT_FALSE(core.armed());
}

TEST(StationCore, ArmsOnlyWithAVehicleStateAndAnchorsAtItsPose) {
  StationCore core;
  StationInput in;
  in.t = 0.0;
  in.command = OperatorCommand::kArm;
  EXPECT_EQ(core.step(in).status, StationStatus::kWaitingForVehicleState);
  EXPECT_FALSE(core.armed());
  in.command = OperatorCommand::kNone;
  in.t = 0.001;
  EXPECT_EQ(core.step(in).status, StationStatus::kWaitingForVehicleState);  // request latched
  const msgs::VehicleState vs = vehicle_at(Vec3(1, -2, 3), Vec3(0, 0, 0.5), msgs::Mode::kHold, 0);
  in.vehicle_state = &vs;
  in.t = 0.002;
  EXPECT_EQ(core.step(in).status, StationStatus::kWaitingForEcho);  // one-way so far
  EXPECT_FALSE(core.armed());
  msgs::Feedback fb = echo_of(core.last_output().reference);
  in.feedback = &fb;
  in.t = 0.003;
  in.feedback_received_t = in.t;
  const StationOutput& out = core.step(in);
  EXPECT_TRUE(core.armed());
  EXPECT_EQ(out.status, StationStatus::kWaitingForTrack);
  EXPECT_EQ(out.reference.mode, msgs::Mode::kTrack);
  EXPECT_EQ(out.reference.anchor_id, 1u);
  EXPECT_TRUE(p_of(out.reference).isApprox(Vec3(1, -2, 3), 1e-12));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.reference.q_WSref[i], vs.q_WS[i], 1e-12);
}

TEST(StationCore, ArmedHandleOffsetMovesTheReferenceInBodyFrame) {
  StationParams params;
  params.rate.a_ref_limit_Sref = Vec3::Zero();  // no slew: exact v_max p_H from the first step
  // Vehicle yawed by 90 deg: body x is world y.
  params.arm_ramp_s = 0.0;                   // and no arming ramp
  StationCore core(params);
  msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3(0, 0, M_PI / 2), msgs::Mode::kHold, 0);
  StationInput in;
  in.vehicle_state = &vs;
  msgs::Feedback fb;
  arm_two_way(core, in, fb);
  vs.mode = msgs::Mode::kTrack;  // the vehicle tracks our anchor
  vs.anchor_id = core.anchor_id();
  in.X_MH.p = Vec3(0.1, 0, 0);
  StationOutput out;
  const double t0 = in.t;
  for (int i = 1; i <= 1000; ++i) {
    in.t = t0 + 0.001 * i;
    fb = echo_of(core.last_output().reference);
    in.feedback_received_t = in.t;
    out = core.step(in);
  }
  EXPECT_NEAR(out.reference.v_ref_Sref[0], 0.1, 1e-12);
  EXPECT_TRUE(p_of(out.reference).isApprox(Vec3(0, 0.1, 0), 1e-9)) << p_of(out.reference).transpose();
}

TEST(StationCore, DisarmHoldsAndRearmReanchorsWithANewId) {
  StationCore core;
  msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3::Zero(), msgs::Mode::kHold, 0);
  StationInput in;
  in.vehicle_state = &vs;
  msgs::Feedback fb;
  arm_two_way(core, in, fb);
  EXPECT_EQ(core.anchor_id(), 1u);
  in.command = OperatorCommand::kDisarm;
  in.t += 0.001;
  EXPECT_EQ(core.step(in).reference.mode, msgs::Mode::kHold);
  vs = vehicle_at(Vec3(0.5, 0.5, 1), Vec3::Zero(), msgs::Mode::kHold, 1);
  in.t += 0.2;
  in.command = OperatorCommand::kArm;
  EXPECT_EQ(core.step(in).status, StationStatus::kWaitingForEcho) << "the last echo is 200 ms old";
  in.t += 0.001;
  const StationOutput& out = arm_two_way(core, in, fb);
  EXPECT_EQ(out.reference.anchor_id, 2u);
  EXPECT_TRUE(p_of(out.reference).isApprox(Vec3(0.5, 0.5, 1)));
  // The new anchor is above anything the vehicle reported (e.g. a restarted station).
  StationCore fresh;
  vs.anchor_id = 41;
  in = StationInput{};
  in.vehicle_state = &vs;
  arm_two_way(fresh, in, fb);
  EXPECT_EQ(fresh.anchor_id(), 42u);
}

TEST(StationCore, VehicleDroppingToHoldDisarmsUntilRearm) {
  StationCore core;
  msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3::Zero(), msgs::Mode::kHold, 0);
  StationInput in;
  in.vehicle_state = &vs;
  msgs::Feedback fb;
  arm_two_way(core, in, fb);
  // The vehicle has not seen the track reference yet: its hold state must not disarm us.
  for (int i = 2; i < 50; ++i) {
    in.t = 0.001 * i;
    EXPECT_EQ(core.step(in).status, StationStatus::kWaitingForTrack);
  }
  EXPECT_TRUE(core.armed());
  vs.mode = msgs::Mode::kTrack;
  vs.anchor_id = 1;
  in.t = 0.05;
  core.step(in);
  EXPECT_TRUE(core.armed());
  // Vehicle watchdog fired: it holds at a pose that drifted a little.
  vs = vehicle_at(Vec3(0.2, 0, 0), Vec3::Zero(), msgs::Mode::kHold, 1);
  in.t = 0.051;
  const StationOutput& out = core.step(in);
  EXPECT_FALSE(core.armed());
  EXPECT_EQ(out.status, StationStatus::kVehicleHeld);
  EXPECT_EQ(out.reference.mode, msgs::Mode::kHold);
  in.t = 0.052;
  core.step(in);
  EXPECT_FALSE(core.armed());  // stays disarmed without an operator command
  in.t = 0.053;
  const StationOutput& rearmed = arm_two_way(core, in, fb);
  EXPECT_EQ(rearmed.reference.anchor_id, 2u);
  EXPECT_TRUE(p_of(rearmed.reference).isApprox(Vec3(0.2, 0, 0)));  // no jump
}

TEST(StationCore, FeedbackWatchdogRampsInteractionToZeroWithin100ms) {
  StationCore core;
  msgs::Feedback fb;
  fb.wrench_ext_S = {-10, 0, 0, 0, 1, 0};
  StationInput in;
  in.feedback = &fb;
  in.feedback_received_t = 1.0;
  struct Case {
    double age;
    double gain_lo, gain_hi;
    StationStatus status;
  };
  const double start = core.params().feedback_ramp_start;
  const double end = core.params().feedback_timeout;
  const double mid_gain = (end - 0.05) / (end - start);
  for (const Case& c : {Case{0.0, 1, 1, StationStatus::kOk}, Case{start, 1, 1, StationStatus::kOk},
                        Case{0.05, mid_gain - 1e-9, mid_gain + 1e-9, StationStatus::kFeedbackStale},
                        Case{0.0999, 0, 0.01, StationStatus::kFeedbackStale},
                        Case{0.1, 0, 0, StationStatus::kFeedbackLost},
                        Case{5.0, 0, 0, StationStatus::kFeedbackLost}}) {
    in.t = 1.0 + c.age;
    const StationOutput& out = core.step(in);
    EXPECT_GE(out.feedback_gain, c.gain_lo) << "age " << c.age;
    EXPECT_LE(out.feedback_gain, c.gain_hi) << "age " << c.age;
    EXPECT_EQ(out.status, c.status) << "age " << c.age;
    EXPECT_NEAR(out.fb.interaction_M[0], -10.0 * out.feedback_gain, 1e-12);
    EXPECT_NEAR(out.tau_fb_M[4], 1.0 * out.feedback_gain, 1e-12);
  }
}

TEST(StationCore, RendersRecenteringPlusInteractionClamped) {
  StationParams params;
  params.feedback.force_limit_M = Vec3::Constant(12.0);
  StationCore core(params);
  msgs::Feedback fb;
  fb.wrench_ext_S = {-10, 2, 0, 0, 0, 0};
  StationInput in;
  in.X_MH.p = Vec3(0.1, 0, 0);  // -5 N recentering along x
  in.feedback = &fb;
  in.feedback_received_t = 0.0;
  const StationOutput& out = core.step(in);
  EXPECT_NEAR(out.fb.recentering_M[0], -5.0, 1e-12);
  EXPECT_NEAR(out.fb.interaction_M[0], -10.0, 1e-12);
  EXPECT_NEAR(out.tau_fb_M[0], -12.0, 1e-12);  // clamped
  EXPECT_NEAR(out.tau_fb_M[1], 2.0, 1e-12);
}

TEST(StationCore, RoundTripFromTheEcho) {
  StationCore core;
  msgs::Feedback fb;
  fb.echo_sequence = 3;
  fb.echo_stamp_ns = 2000000000;  // sent at 2.0 s station clock
  fb.echo_held_ns = 4000000;      // 4 ms at the vehicle
  StationInput in;
  in.t = 2.02;
  in.feedback = &fb;
  in.feedback_received_t = 2.015;
  EXPECT_NEAR(core.step(in).round_trip, 0.011, 1e-9);
}

TEST(StationCore, NonFiniteHandlePoseFreezesAndRendersNothing) {
  StationCore core;
  const msgs::VehicleState vs = vehicle_at(Vec3(1, 1, 1), Vec3::Zero(), msgs::Mode::kHold, 0);
  StationInput in;
  in.vehicle_state = &vs;
  msgs::Feedback fb;
  arm_two_way(core, in, fb);
  in.X_MH.p = Vec3(std::nan(""), 0, 0);
  in.t += 0.001;
  const StationOutput& out = core.step(in);
  EXPECT_EQ(out.status, StationStatus::kInvalidInput);
  EXPECT_TRUE(out.tau_fb_M.isZero(0.0));
  EXPECT_TRUE(p_of(out.reference).isApprox(Vec3(1, 1, 1)));
  EXPECT_TRUE(p_of(out.reference).allFinite());
}

}  // namespace
}  // namespace teleop::station

namespace teleop::station {
namespace {

// The vehicle may still be settling onto its hold pose when a station arms: anchoring at
// the pose it holds (not the one it has reached) keeps its reference continuous.
TEST(StationCore, ArmingAnchorsAtTheHeldReferenceNotTheMeasuredPose) {
  StationCore core;
  msgs::VehicleState vs = vehicle_at(Vec3(1.0, 2.0, 3.0), Vec3::Zero(), msgs::Mode::kHold, 0);
  vs.p_WSref = {1.01, 2.0, 3.0};  // 1 cm ahead of where the vehicle is
  math::quat_to_wxyz(math::Quat(exp_so3(Vec3(0, 0, 0.02))), vs.q_WSref);
  StationInput in;
  in.t = 1.0;
  in.vehicle_state = &vs;
  msgs::Feedback fb;
  const StationOutput out = arm_two_way(core, in, fb);
  ASSERT_TRUE(core.armed());
  EXPECT_NEAR((p_of(out.reference) - Vec3(1.01, 2.0, 3.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.reference.q_WSref[3], std::sin(0.01), 1e-9);
}

}  // namespace
}  // namespace teleop::station

namespace teleop::station {
namespace {

// Arming on a two-way link: one row per Feedback the station holds when the VehicleState is
// there, 10 ms after the arm request at t = 1 s (the station runs from t = 0.9 s); the
// expected outcome beside it. Timeout 100 ms (StationParams::feedback_timeout).
TEST(StationCore, ArmsOnlyOnAFreshEchoOfOurOwnReference) {
  struct Case {
    const char* name;
    bool has_feedback;
    std::uint64_t echo_sequence;  // 0: the vehicle has received no reference
    double echo_stamp_s;          // stamp of the reference echoed (station clock)
    double held_s;                // how long the vehicle had held it
    double received_s;            // when the Feedback was received
    bool arms;
  };
  const double t = 1.010;
  const Case cases[] = {
      {"no feedback: only the vehicle -> station direction", false, 0, 0, 0, 0, false},
      {"feedback, vehicle received no reference", true, 0, 0, 0, t, false},
      {"fresh echo of a hold reference sent before the request", true, 5, 0.999, 0.0, t, true},
      {"echo of a reference of an earlier session (before our first)", true, 99, 0.2, 0.0, t, false},
      {"echo from the future (not our clock)", true, 5, 1.5, 0.0, t, false},
      {"fresh echo, feedback older than the timeout", true, 5, 1.0, 0.0, t - 0.1001, false},
      {"echo of a reference the vehicle held past the timeout", true, 5, 1.0, 0.1001, t, false},
      {"echo of the request's own hold reference", true, 5, 1.0, 0.0, t, true},
      {"echo 9 ms old, held 1 ms", true, 5, 1.005, 0.001, t - 0.009, true},
      {"echo received after this cycle's clock was read (age < 0)", true, 5, 1.005, 0.0, t + 0.0002, true},
  };
  for (const Case& c : cases) {
    StationCore core;
    const msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3::Zero(), msgs::Mode::kHold, 0);
    StationInput in;
    in.t = 0.9;
    core.step(in);  // our first reference
    in.t = 1.0;
    in.vehicle_state = &vs;
    in.command = OperatorCommand::kArm;
    EXPECT_EQ(core.step(in).status, StationStatus::kWaitingForEcho) << c.name;
    msgs::Feedback fb;
    fb.echo_sequence = c.echo_sequence;
    fb.echo_stamp_ns = static_cast<std::int64_t>(std::llround(c.echo_stamp_s * 1e9));
    fb.echo_held_ns = static_cast<std::int64_t>(std::llround(c.held_s * 1e9));
    in.command = OperatorCommand::kNone;
    in.t = t;
    in.feedback = c.has_feedback ? &fb : nullptr;
    in.feedback_received_t = c.received_s;
    const StationOutput& out = core.step(in);
    EXPECT_EQ(core.armed(), c.arms) << c.name;
    EXPECT_EQ(out.reference.mode, c.arms ? msgs::Mode::kTrack : msgs::Mode::kHold) << c.name;
    EXPECT_EQ(out.status, c.arms ? StationStatus::kWaitingForTrack : StationStatus::kWaitingForEcho) << c.name;
  }
}

// A handle deflected while the station waits for the echo and for the vehicle to track: the
// command is zero until the vehicle tracks our anchor, then rises linearly over arm_ramp_s.
// No slew limit, so v_ref is exactly gain * v_max * p_H.
TEST(StationCore, CommandStartsFromRestAndRampsOnceTheVehicleTracks) {
  StationParams params;
  params.rate.a_ref_limit_Sref = Vec3::Zero();
  params.arm_ramp_s = 0.2;
  StationCore core(params);
  msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3::Zero(), msgs::Mode::kHold, 0);
  StationInput in;
  in.t = 1.0;
  in.vehicle_state = &vs;
  in.X_MH.p = Vec3(0.1, 0, 0);  // deflected all along: v_max p_H = 0.1 m/s
  msgs::Feedback fb;
  const auto step_heard = [&](double t) {
    in.t = t;
    fb = echo_of(core.last_output().reference);
    in.feedback_received_t = t;
    return core.step(in);
  };
  arm_two_way(core, in, fb);
  for (int i = 1; i <= 50; ++i) {  // 50 ms armed, the vehicle not tracking yet
    const StationOutput out = step_heard(1.001 + 0.001 * i);
    ASSERT_EQ(out.status, StationStatus::kWaitingForTrack);
    ASSERT_EQ(out.reference.v_ref_Sref[0], 0.0) << "command before the vehicle tracks";
  }
  vs.mode = msgs::Mode::kTrack;
  vs.anchor_id = core.anchor_id();
  struct Row { int ms_after_track; double gain; };
  int ms = 0;
  for (const Row& r : {Row{1, 0.005}, Row{100, 0.5}, Row{200, 1.0}, Row{300, 1.0}}) {
    StationOutput out;
    for (; ms < r.ms_after_track; ++ms) out = step_heard(1.052 + 0.001 * ms);
    EXPECT_NEAR(out.command_gain, r.gain, 1e-9) << r.ms_after_track << " ms";
    EXPECT_NEAR(out.reference.v_ref_Sref[0], 0.1 * r.gain, 1e-9) << r.ms_after_track << " ms";
  }
}

// Armed at t = 1 s on a two-way link with a 0.1 s ramp, the vehicle tracking our anchor, the
// handle deflected by 0.1 m along x (no slew limit: the command is 0.1 m/s times the gain).
struct ArmedAndTracking {
  StationParams params = [] {
    StationParams p;
    p.rate.a_ref_limit_Sref = Vec3::Zero();
    p.arm_ramp_s = 0.1;
    return p;
  }();
  StationCore core{params};
  msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3::Zero(), msgs::Mode::kHold, 0);
  StationInput in;
  msgs::Feedback fb;
  ArmedAndTracking() {
    in.t = 1.0;
    in.vehicle_state = &vs;
    arm_two_way(core, in, fb);
    vs.mode = msgs::Mode::kTrack;
    vs.anchor_id = core.anchor_id();
    in.X_MH.p = Vec3(0.1, 0, 0);
  }
};

// After an outage of the echo (a reference outage seen from the station while its Feedback
// still flows, or no Feedback at all) the command goes to zero and ramps again from zero.
TEST(StationCore, LostEchoStopsTheCommandWhichRampsAgainFromRest) {
  ArmedAndTracking a;
  StationCore& core = a.core;
  StationInput& in = a.in;
  msgs::Feedback& fb = a.fb;
  double t = in.t;
  const auto step = [&](bool heard) {
    t += 0.001;
    in.t = t;
    if (heard) {
      fb = echo_of(core.last_output().reference);
      in.feedback_received_t = t;
    }
    return core.step(in);
  };
  for (int i = 0; i < 200; ++i) step(true);
  ASSERT_NEAR(core.last_output().command_gain, 1.0, 1e-12);
  // The echo stays the last one: after feedback_timeout it is stale.
  StationOutput out;
  for (int i = 0; i < 101; ++i) out = step(false);  // age 101 ms > 100 ms
  EXPECT_TRUE(core.armed());
  EXPECT_EQ(out.command_gain, 0.0);
  EXPECT_EQ(out.reference.v_ref_Sref[0], 0.0);
  EXPECT_EQ(out.status, StationStatus::kFeedbackLost);
  // The vehicle still sends fresh Feedback but echoes a reference held past the timeout.
  fb.echo_held_ns = 150'000'000;
  in.feedback_received_t = t;
  out = step(false);
  EXPECT_EQ(out.status, StationStatus::kWaitingForEcho);
  EXPECT_EQ(out.reference.v_ref_Sref[0], 0.0);
  out = step(true);  // heard again: from rest
  EXPECT_NEAR(out.command_gain, 0.01, 1e-9);
  EXPECT_NEAR(out.reference.v_ref_Sref[0], 0.001, 1e-9);
}

// A single Feedback whose echo fails the check (here: a reference the vehicle held past the
// timeout, as a burst of lost references makes it) between good ones holds the gain: only an
// echo missing for longer than feedback_timeout restarts the command from rest.
TEST(StationCore, ASingleBadEchoHoldsTheGainInsteadOfRestartingTheRamp) {
  ArmedAndTracking a;
  StationCore& core = a.core;
  StationInput& in = a.in;
  msgs::Feedback& fb = a.fb;
  const auto step = [&](double held_s) {
    in.t += 0.001;
    fb = echo_of(core.last_output().reference, held_s);
    in.feedback_received_t = in.t;
    return core.step(in);
  };
  for (int i = 0; i < 50; ++i) step(0.0);
  const double gain = core.last_output().command_gain;
  ASSERT_GT(gain, 0.4);  // half-way up the 0.1 s ramp
  ASSERT_LT(gain, 0.6);
  EXPECT_EQ(step(0.15).command_gain, gain);          // the bad echo: held, not reset
  EXPECT_NEAR(step(0.0).command_gain, gain + 0.01, 1e-9);  // and the ramp goes on
}

TEST(StationCore, StatusNamesAreDistinct) {
  const StationStatus all[] = {StationStatus::kOk,           StationStatus::kWaitingForVehicleState,
                               StationStatus::kFeedbackStale, StationStatus::kFeedbackLost,
                               StationStatus::kVehicleHeld,   StationStatus::kInvalidInput,
                               StationStatus::kWaitingForEcho, StationStatus::kWaitingForTrack};
  for (const StationStatus a : all)
    for (const StationStatus b : all)
      if (a != b) {
        EXPECT_STRNE(to_string(a), to_string(b));
      }
  EXPECT_STREQ(to_string(StationStatus::kWaitingForEcho), "waiting_for_echo");
}

}  // namespace
}  // namespace teleop::station
