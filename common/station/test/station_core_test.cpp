// StationCore: reference header and integration, arming/anchoring, vehicle-hold handling,
// feedback watchdog ramp, rendered wrench.

#include "station/station_core.hpp"

#include <gtest/gtest.h>

namespace teleop::station {
namespace {

using math::exp_so3;
using math::Vec3;

msgs::VehicleState vehicle_at(const Vec3& p, const Vec3& rotvec, msgs::Mode mode,
                              std::uint32_t anchor) {
  msgs::VehicleState vs;
  for (int i = 0; i < 3; ++i) vs.p_W_S[i] = p[i];
  math::quat_to_wxyz(math::Quat(exp_so3(rotvec)), vs.q_W_S);
  vs.p_ref_W = vs.p_W_S;  // settled: holding exactly where it is
  vs.q_W_Sref = vs.q_W_S;
  vs.mode = mode;
  vs.anchor_id = anchor;
  return vs;
}

Vec3 p_of(const msgs::Reference& r) { return Vec3(r.p_ref_W[0], r.p_ref_W[1], r.p_ref_W[2]); }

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
  const StationOutput& out = core.step(in);
  EXPECT_TRUE(core.armed());
  EXPECT_EQ(out.reference.mode, msgs::Mode::kTrack);
  EXPECT_EQ(out.reference.anchor_id, 1u);
  EXPECT_TRUE(p_of(out.reference).isApprox(Vec3(1, -2, 3), 1e-12));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.reference.q_W_Sref[i], vs.q_W_S[i], 1e-12);
}

TEST(StationCore, ArmedHandleOffsetMovesTheReferenceInBodyFrame) {
  StationParams params;
  params.rate.a_ref_limit_S = Vec3::Zero();  // no slew: exact v_max p_H from the first step
  StationCore core(params);
  // Vehicle yawed by 90 deg: body x is world y.
  const msgs::VehicleState vs =
      vehicle_at(Vec3::Zero(), Vec3(0, 0, M_PI / 2), msgs::Mode::kHold, 0);
  StationInput in;
  in.vehicle_state = &vs;
  in.command = OperatorCommand::kArm;
  in.t = 0.0;
  core.step(in);
  in.command = OperatorCommand::kNone;
  in.X_MH.p = Vec3(0.1, 0, 0);
  StationOutput out;
  for (int i = 1; i <= 1000; ++i) {
    in.t = 0.001 * i;
    out = core.step(in);
  }
  EXPECT_NEAR(out.reference.v_ref_S[0], 0.1, 1e-12);
  EXPECT_TRUE(p_of(out.reference).isApprox(Vec3(0, 0.1, 0), 1e-9)) << p_of(out.reference).transpose();
}

TEST(StationCore, DisarmHoldsAndRearmReanchorsWithANewId) {
  StationCore core;
  msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3::Zero(), msgs::Mode::kHold, 0);
  StationInput in;
  in.vehicle_state = &vs;
  in.command = OperatorCommand::kArm;
  core.step(in);
  EXPECT_EQ(core.anchor_id(), 1u);
  in.command = OperatorCommand::kDisarm;
  in.t = 0.001;
  EXPECT_EQ(core.step(in).reference.mode, msgs::Mode::kHold);
  vs = vehicle_at(Vec3(0.5, 0.5, 1), Vec3::Zero(), msgs::Mode::kHold, 1);
  in.command = OperatorCommand::kArm;
  in.t = 0.002;
  const StationOutput& out = core.step(in);
  EXPECT_EQ(out.reference.anchor_id, 2u);
  EXPECT_TRUE(p_of(out.reference).isApprox(Vec3(0.5, 0.5, 1)));
  // The new anchor is above anything the vehicle reported (e.g. a restarted station).
  StationCore fresh;
  vs.anchor_id = 41;
  in.t = 0.0;
  fresh.step(in);
  EXPECT_EQ(fresh.anchor_id(), 42u);
}

TEST(StationCore, VehicleDroppingToHoldDisarmsUntilRearm) {
  StationCore core;
  msgs::VehicleState vs = vehicle_at(Vec3::Zero(), Vec3::Zero(), msgs::Mode::kHold, 0);
  StationInput in;
  in.vehicle_state = &vs;
  in.command = OperatorCommand::kArm;
  core.step(in);
  in.command = OperatorCommand::kNone;
  // The vehicle has not seen the track reference yet: its hold state must not disarm us.
  for (int i = 1; i < 50; ++i) {
    in.t = 0.001 * i;
    core.step(in);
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
  in.command = OperatorCommand::kArm;
  in.t = 0.053;
  const StationOutput& rearmed = core.step(in);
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
  in.command = OperatorCommand::kArm;
  core.step(in);
  in.command = OperatorCommand::kNone;
  in.X_MH.p = Vec3(std::nan(""), 0, 0);
  in.t = 0.001;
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
  vs.p_ref_W = {1.01, 2.0, 3.0};  // 1 cm ahead of where the vehicle is
  math::quat_to_wxyz(math::Quat(exp_so3(Vec3(0, 0, 0.02))), vs.q_W_Sref);
  StationInput in;
  in.t = 1.0;
  in.vehicle_state = &vs;
  in.command = OperatorCommand::kArm;
  const StationOutput& out = core.step(in);
  ASSERT_TRUE(core.armed());
  EXPECT_NEAR((p_of(out.reference) - Vec3(1.01, 2.0, 3.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(out.reference.q_W_Sref[3], std::sin(0.01), 1e-9);
}

}  // namespace
}  // namespace teleop::station
