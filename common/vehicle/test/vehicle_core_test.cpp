// VehicleCore: hold at start, tracking, reference watchdog with stale-anchor rejection,
// feedback echo, state and counters.

#include "vehicle/vehicle_core.hpp"

#include <gtest/gtest.h>

namespace teleop::vehicle {
namespace {

using math::exp_so3;

msgs::Reference track_ref(std::uint32_t anchor, const Vec3& p, std::uint64_t seq) {
  msgs::Reference r;
  r.header.sequence_number = seq;
  r.header.stamp_ns = static_cast<std::int64_t>(seq) * 1000000;
  for (int i = 0; i < 3; ++i) r.p_WSref[i] = p[i];
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = anchor;
  return r;
}

VehicleInput at(double t, const Vec3& p) {
  VehicleInput in;
  in.t = t;
  in.state.X_WS.p = p;
  return in;
}

// These references start far from the hold pose on purpose; the arming-distance rule has
// its own test below.
VehicleParams wide_arming() {
  VehicleParams p;
  p.arm_max_offset_m = 10.0;
  p.arm_max_offset_rad = 3.2;
  return p;
}

TEST(VehicleCore, RefusesANewAnchorFarFromTheHeldPose) {
  VehicleCore core;
  core.step(at(0.0, Vec3::Zero()));
  msgs::Reference far = track_ref(1, Vec3(0.39, 0, 0), 1);  // a previous session's reference
  VehicleInput in = at(0.001, Vec3::Zero());
  in.reference = &far;
  in.reference_received_t = 0.001;
  const VehicleOutput& refused = core.step(in);
  EXPECT_EQ(refused.mode, msgs::Mode::kHold);
  EXPECT_EQ(refused.status, VehicleStatus::kAnchorTooFar);
  EXPECT_TRUE(refused.X_WSref.p.isZero());
  msgs::Reference near = track_ref(2, Vec3(0.001, 0, 0), 2);  // re-anchored where we hold
  in = at(0.002, Vec3::Zero());
  in.reference = &near;
  in.reference_received_t = 0.002;
  EXPECT_EQ(core.step(in).mode, msgs::Mode::kTrack);
  EXPECT_EQ(core.anchor_id(), 2u);
}

TEST(VehicleCore, StartsInHoldAtTheMeasuredPoseWithGravityCompensation) {
  VehicleCore core;
  const VehicleOutput& out = core.step(at(0.0, Vec3(1, 2, 3)));
  EXPECT_EQ(out.mode, msgs::Mode::kHold);
  EXPECT_TRUE(out.X_WSref.p.isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(out.error.pose().isZero(1e-15));
  EXPECT_NEAR(out.u_S[2], 4.5 * 9.81, 1e-12);
  // Later measurements drift; the hold pose is the one captured on entry.
  const VehicleOutput& later = core.step(at(0.001, Vec3(1.1, 2, 3)));
  EXPECT_TRUE(later.X_WSref.p.isApprox(Vec3(1, 2, 3)));
  EXPECT_NEAR(later.error.e_p.x(), 0.1, 1e-12);
  EXPECT_LT(later.u_S[0], 0.0);  // spring pulls back
}

TEST(VehicleCore, TracksANewAnchorAndExtrapolatesAHeldReference) {
  VehicleCore core(wide_arming());  // about anchors, not the arming distance
  core.step(at(0.0, Vec3::Zero()));
  msgs::Reference r = track_ref(1, Vec3(0.5, 0, 0), 1);
  r.v_ref_Sref = {0.2, 0, 0};
  VehicleInput in = at(0.01, Vec3::Zero());
  in.reference = &r;
  in.reference_received_t = 0.0;  // 10 ms old
  const VehicleOutput& out = core.step(in);
  EXPECT_EQ(out.mode, msgs::Mode::kTrack);
  EXPECT_EQ(core.anchor_id(), 1u);
  EXPECT_NEAR(out.X_WSref.p.x(), 0.5 + 0.2 * 0.01, 1e-12);
  EXPECT_NEAR(out.v_ref_W.x(), 0.2, 1e-12);
  EXPECT_GT(out.u_S[0], 0.0);  // pulled toward the reference
  EXPECT_EQ(out.status, VehicleStatus::kOk);
}

TEST(VehicleCore, WatchdogHoldsAndIgnoresTheStaleAnchorUntilRearm) {
  VehicleCore core(wide_arming());  // about anchors, not the arming distance
  msgs::Reference r = track_ref(1, Vec3(0.3, 0, 0), 1);
  VehicleInput in = at(0.0, Vec3::Zero());
  in.reference = &r;
  in.reference_received_t = 0.0;
  core.step(in);
  ASSERT_EQ(core.mode(), msgs::Mode::kTrack);
  in = at(0.1, Vec3(0.25, 0, 0));  // exactly at the timeout: still tracking
  in.reference = &r;
  EXPECT_EQ(core.step(in).mode, msgs::Mode::kTrack);
  in = at(0.1005, Vec3(0.26, 0, 0));
  in.reference = &r;
  const VehicleOutput& held = core.step(in);
  EXPECT_EQ(held.mode, msgs::Mode::kHold);
  EXPECT_EQ(held.status, VehicleStatus::kReferenceTimeout);
  EXPECT_EQ(core.reference_timeouts(), 1u);
  EXPECT_EQ(held.vehicle_state.reference_timeouts, 1u);
  EXPECT_TRUE(held.X_WSref.p.isApprox(Vec3(0.26, 0, 0)));  // holds where it was
  EXPECT_TRUE(held.v_ref_W.isZero(0.0));
  // The link comes back with the old anchor: ignored, no jump to x = 0.3.
  msgs::Reference late = track_ref(1, Vec3(0.3, 0, 0), 2);
  in = at(0.2, Vec3(0.26, 0, 0));
  in.reference = &late;
  in.reference_received_t = 0.2;
  const VehicleOutput& ignored = core.step(in);
  EXPECT_EQ(ignored.mode, msgs::Mode::kHold);
  EXPECT_EQ(ignored.status, VehicleStatus::kStaleAnchorIgnored);
  EXPECT_TRUE(ignored.X_WSref.p.isApprox(Vec3(0.26, 0, 0)));
  EXPECT_EQ(ignored.vehicle_state.anchor_id, 1u);
  // Re-arm: new anchor at the current pose.
  msgs::Reference rearm = track_ref(2, Vec3(0.26, 0, 0), 3);
  in.reference = &rearm;
  in.t = 0.201;
  in.reference_received_t = 0.201;
  const VehicleOutput& back = core.step(in);
  EXPECT_EQ(back.mode, msgs::Mode::kTrack);
  EXPECT_EQ(back.vehicle_state.anchor_id, 2u);
  EXPECT_EQ(core.reference_timeouts(), 1u);
}

TEST(VehicleCore, NoReferenceWhileTrackingIsATimeout) {
  VehicleCore core;
  msgs::Reference r = track_ref(1, Vec3::Zero(), 1);
  VehicleInput in = at(0.0, Vec3::Zero());
  in.reference = &r;
  core.step(in);
  in.reference = nullptr;
  in.t = 0.001;
  EXPECT_EQ(core.step(in).mode, msgs::Mode::kHold);
  EXPECT_EQ(core.reference_timeouts(), 1u);
}

TEST(VehicleCore, HoldReferenceCapturesThePoseAtThatMoment) {
  VehicleCore core(wide_arming());  // about anchors, not the arming distance
  msgs::Reference r = track_ref(1, Vec3(1, 0, 0), 1);
  VehicleInput in = at(0.0, Vec3::Zero());
  in.reference = &r;
  core.step(in);
  r.mode = msgs::Mode::kHold;
  r.header.sequence_number = 2;
  in = at(0.001, Vec3(0.4, 0.1, 0));
  in.reference = &r;
  in.reference_received_t = 0.001;
  const VehicleOutput& out = core.step(in);
  EXPECT_EQ(out.mode, msgs::Mode::kHold);
  EXPECT_TRUE(out.X_WSref.p.isApprox(Vec3(0.4, 0.1, 0)));
  EXPECT_EQ(core.reference_timeouts(), 0u);  // a commanded hold is not a timeout
}

TEST(VehicleCore, FeedbackEchoesTheReferenceAndCarriesTheWrench) {
  VehicleParams params;
  params.vehicle_id = 9;
  VehicleCore core(params);
  msgs::Reference r = track_ref(1, Vec3::Zero(), 17);
  r.header.stamp_ns = 123456789;
  VehicleInput in = at(2.0, Vec3::Zero());
  in.reference = &r;
  in.reference_received_t = 1.997;
  in.wrench_ext_S << -8, 0, 1, 0, -0.6, 0;
  in.in_contact = true;
  const VehicleOutput& out = core.step(in);
  EXPECT_EQ(out.feedback.header.vehicle_id, 9u);
  EXPECT_EQ(out.feedback.header.sequence_number, 1u);
  EXPECT_EQ(out.feedback.header.stamp_ns, 2000000000);
  EXPECT_EQ(out.feedback.echo_sequence, 17u);
  EXPECT_EQ(out.feedback.echo_stamp_ns, 123456789);
  EXPECT_EQ(out.feedback.echo_held_ns, 3000000);
  EXPECT_TRUE(out.feedback.in_contact);
  EXPECT_DOUBLE_EQ(out.feedback.wrench_ext_S[0], -8.0);
  EXPECT_DOUBLE_EQ(out.feedback.wrench_ext_S[4], -0.6);
  in.t = 2.001;
  EXPECT_EQ(core.step(in).feedback.header.sequence_number, 2u);
}

TEST(VehicleCore, StateReportsPoseTwistModeAndCounters) {
  VehicleCore core;
  core.note_reference_valid();
  core.note_reference_valid();
  core.note_reference_rejected();
  core.note_deadline_missed();
  VehicleInput in = at(0.5, Vec3(1, 2, 3));
  in.state.X_WS.R = exp_so3(Vec3(0, 0, 0.3));
  in.state.v_W = Vec3(0.1, 0.2, 0.3);
  in.state.w_S = Vec3(-0.1, 0, 0.1);
  const msgs::VehicleState& vs = core.step(in).vehicle_state;
  EXPECT_EQ(vs.references_valid, 2u);
  EXPECT_EQ(vs.references_rejected, 1u);
  EXPECT_EQ(vs.deadline_missed, 1u);
  EXPECT_EQ(vs.mode, msgs::Mode::kHold);
  EXPECT_DOUBLE_EQ(vs.p_WS[2], 3.0);
  EXPECT_DOUBLE_EQ(vs.v_W[1], 0.2);
  EXPECT_DOUBLE_EQ(vs.w_S[2], 0.1);
  EXPECT_NEAR(vs.q_WS[0], std::cos(0.15), 1e-12);
  EXPECT_NEAR(vs.q_WS[3], std::sin(0.15), 1e-12);
}

TEST(VehicleCore, NonFiniteMeasurementUsesTheLastGoodOne) {
  VehicleCore core;
  core.step(at(0.0, Vec3(1, 0, 0)));
  VehicleInput in = at(0.001, Vec3(std::nan(""), 0, 0));
  in.wrench_ext_S[0] = std::nan("");
  const VehicleOutput& out = core.step(in);
  EXPECT_EQ(out.status, VehicleStatus::kInvalidInput);
  EXPECT_TRUE(out.u_S.allFinite());
  EXPECT_DOUBLE_EQ(out.vehicle_state.p_WS[0], 1.0);
}

}  // namespace
}  // namespace teleop::vehicle
