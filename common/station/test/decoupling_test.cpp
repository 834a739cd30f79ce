// Decoupling aids: off by default (identity), snapping keeps the dominant set with
// hysteresis, adaptive stiffening renders a stiffer spring on the off axes only and relaxes
// as the intent spreads, locks follow operator commands, and every transition stays within
// the configured wrench rate. Plus their wiring through StationCore.

#include "station/decoupling.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "station/station_core.hpp"
#include "two_way_link.hpp"

namespace teleop::station {
namespace {

using math::Vec3;

constexpr double kDt = 0.001;

Vec6 u_of(double x, double y, double z, double r, double p, double w) {
  return (Vec6() << x, y, z, r, p, w).finished();
}

// Handle held so that eq. (8)-(9) with gains 1 give `u` (small rotations: vee(exp(w)) ~ w).
SE3 handle_for(const Vec6& u) {
  SE3 X;
  X.p = u.head<3>();
  X.R = math::exp_so3(Vec3(u.tail<3>()));
  return X;
}

Twist run(Decoupler& d, const Vec6& u, double seconds) {
  Twist out = Twist::Zero();
  const SE3 X = handle_for(u);
  for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) out = d.step(u, X, Twist::Zero(), kDt);
  return out;
}

TEST(Decoupler, AllOffIsTheIdentity) {
  Decoupler d;
  EXPECT_FALSE(d.any_enabled());
  const Vec6 u = u_of(0.05, 0.02, -0.01, 0.1, 0, 0.02);
  EXPECT_TRUE(run(d, u, 0.5).isApprox(u, 0.0));
  EXPECT_TRUE(d.status().tau_aid_M.isZero(0.0));
  EXPECT_FALSE(d.set_lock(AxisLock::kX));  // locks not enabled
  EXPECT_EQ(d.status().lock, AxisLock::kFree);
}

TEST(Decoupler, SnappingKeepsTheDominantSetWithHysteresis) {
  DecouplingParams p;
  p.snap.enabled = true;
  Decoupler d(p);
  // y dominates, z leaks 30 % of it: z is dropped, y kept.
  Twist out = run(d, u_of(0, 0.05, 0.015, 0, 0, 0), 0.5);
  EXPECT_EQ(d.status().dominant_axis, 1);
  EXPECT_DOUBLE_EQ(out[1], 0.05);
  EXPECT_DOUBLE_EQ(out[2], 0.0);
  // z rises to 60 % (between enter 0.5 and exit 0.65): still snapped (hysteresis).
  out = run(d, u_of(0, 0.05, 0.03, 0, 0, 0), 0.5);
  EXPECT_DOUBLE_EQ(out[2], 0.0);
  // ... above exit: released, and back in smoothly (weight rate 5 /s).
  out = run(d, u_of(0, 0.05, 0.036, 0, 0, 0), 0.5);
  EXPECT_DOUBLE_EQ(out[2], 0.036);
  // A diagonal with a yaw: both kept, the small leak on x dropped.
  Decoupler diag(p);
  out = run(diag, u_of(0.01, 0.04, 0, 0, 0, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(out[1], 0.04);
  EXPECT_DOUBLE_EQ(out[5], 0.25);
  EXPECT_DOUBLE_EQ(out[0], 0.0);
}

TEST(Decoupler, NothingDominatesAtRest) {
  DecouplingParams p;
  p.snap.enabled = true;
  p.adaptive.enabled = true;
  Decoupler d(p);
  const Vec6 tremor = u_of(0.004, 0.001, 0, 0, 0.01, 0);  // below 0.2 of every scale
  EXPECT_TRUE(run(d, tremor, 1.0).isApprox(tremor, 0.0));
  EXPECT_EQ(d.status().dominant_axis, -1);
  EXPECT_TRUE(d.status().stiffening.isZero(0.0));
}

TEST(Decoupler, AdaptiveStiffensOnlyTheOffAxesAndRelaxesWhenTheIntentSpreads) {
  DecouplingParams p;
  p.adaptive.enabled = true;
  Decoupler d(p);
  const Vec6 u = u_of(0.05, 0.005, 0, 0, 0, 0.01);
  const Twist out = run(d, u, 1.0);
  EXPECT_TRUE(out.isApprox(u, 0.0));  // the command itself is untouched
  const DecouplingStatus& s = d.status();
  EXPECT_DOUBLE_EQ(s.stiffening[0], 0.0);
  EXPECT_DOUBLE_EQ(s.stiffening[1], 1.0);
  EXPECT_DOUBLE_EQ(s.stiffening[5], 1.0);
  EXPECT_NEAR(s.tau_aid_M[0], 0.0, 1e-15);
  EXPECT_NEAR(s.tau_aid_M[1], -p.adaptive.K_extra[1] * 0.005, 1e-12);
  EXPECT_NEAR(s.tau_aid_M[5], -p.adaptive.K_extra[5] * std::sin(0.01), 1e-12);  // vee(exp w)
  // y now half of x: halfway between ratio_stiff (0.35) and ratio_soft (0.6) is 0.475.
  run(d, u_of(0.05, 0.02375, 0, 0, 0, 0), 1.0);
  EXPECT_NEAR(d.status().stiffening[1], 0.5, 1e-3);
  run(d, u_of(0.05, 0.04, 0, 0, 0, 0), 1.0);  // a diagonal: relaxed
  EXPECT_DOUBLE_EQ(d.status().stiffening[1], 0.0);
}

TEST(Decoupler, LocksFollowTheOperatorAndRenderASpring) {
  DecouplingParams p;
  p.lock.enabled = true;
  Decoupler d(p);
  const Vec6 u = u_of(0.05, 0.01, 0, 0.1, 0, 0.2);
  EXPECT_TRUE(run(d, u, 0.5).isApprox(u, 0.0));
  ASSERT_TRUE(d.set_lock(AxisLock::kTranslationOnly));
  Twist out = run(d, u, 1.0);
  EXPECT_TRUE(out.head<3>().isApprox(u.head<3>(), 0.0));
  EXPECT_TRUE(out.tail<3>().isZero(0.0));
  EXPECT_NEAR(d.status().tau_aid_M[5], -p.lock.K[5] * math::vee(handle_for(u).R)[2], 1e-9);
  EXPECT_DOUBLE_EQ(d.status().tau_aid_M[0], 0.0);
  ASSERT_TRUE(d.set_lock(AxisLock::kYaw));
  out = run(d, u, 1.0);
  EXPECT_TRUE(out.head<5>().isZero(0.0));
  EXPECT_DOUBLE_EQ(out[5], 0.2);
  ASSERT_TRUE(d.set_lock(AxisLock::kFree));
  EXPECT_TRUE(run(d, u, 1.0).isApprox(u, 0.0));
  EXPECT_TRUE(d.status().tau_aid_M.isZero(1e-12));

  AxisLock parsed = AxisLock::kFree;
  EXPECT_TRUE(axis_lock_from_string("rotation_only", &parsed));
  EXPECT_EQ(parsed, AxisLock::kRotationOnly);
  EXPECT_STREQ(to_string(AxisLock::kPitch), "pitch");
  EXPECT_FALSE(axis_lock_from_string("sideways", &parsed));
  EXPECT_EQ(locked_axes(AxisLock::kZ), u_of(1, 1, 0, 1, 1, 1));
}

TEST(Decoupler, TransitionsStayWithinTheWrenchRate) {
  DecouplingParams p;
  p.adaptive.enabled = true;
  p.lock.enabled = true;
  p.snap.enabled = true;
  Decoupler d(p);
  // Handle held still far off on y and roll (a large aid wrench): each engagement and
  // release may change the rendered aid by at most wrench_rate * dt per step.
  const Vec6 u = u_of(0.08, 0.025, 0, 0.05, 0, 0);
  const SE3 X = handle_for(u);
  Wrench last = Wrench::Zero();
  double worst = 0.0;
  for (int k = 0; k < 6000; ++k) {
    if (k == 2000) d.set_lock(AxisLock::kX);
    if (k == 4000) d.set_lock(AxisLock::kFree);
    const bool engaged = k < 5000;  // then disarmed: everything eases out
    d.step(u, X, Twist::Zero(), kDt, engaged);
    const Wrench w = d.status().tau_aid_M;
    for (int i = 0; i < 6; ++i) {
      worst = std::max(worst, std::abs(w[i] - last[i]) / (p.wrench_rate[i] * kDt));
    }
    last = w;
  }
  EXPECT_LE(worst, 1.0 + 1e-9);
  EXPECT_GT(worst, 0.5);  // the limit was actually exercised
  EXPECT_TRUE(last.isZero(1e-12));
}

msgs::VehicleState hold_state() {
  msgs::VehicleState vs;
  vs.mode = msgs::Mode::kHold;
  return vs;
}

TEST(StationCoreDecoupling, AidWrenchIsRenderedAndLocksComeFromTheInput) {
  StationParams params;
  params.rate.a_ref_limit_Sref = Vec3::Zero();
  params.rate.alpha_ref_limit_Sref = Vec3::Zero();
  params.decoupling.lock.enabled = true;
  params.decoupling.adaptive.enabled = true;
  params.arm_ramp_s = 0.0;  // the command from the first tracking step
  StationCore core(params);
  msgs::VehicleState vs = hold_state();
  StationInput in;
  in.vehicle_state = &vs;
  in.X_MH.p = Vec3(0.05, 0.005, 0);
  msgs::Feedback fb;
  testing::arm_two_way(core, in, fb);
  vs.mode = msgs::Mode::kTrack;  // the vehicle tracks our anchor
  vs.anchor_id = core.anchor_id();
  StationOutput out;
  for (int k = 2; k <= 1500; ++k) out = testing::step_two_way(core, in, fb, kDt * k);  // past adaptive.engage_after_s
  EXPECT_NEAR(out.reference.v_ref_Sref[1], 0.005, 1e-12);  // adaptive does not touch the command
  EXPECT_NEAR(out.tau_fb_M[1], -50 * 0.005 - params.decoupling.adaptive.K_extra[1] * 0.005, 1e-9);
  EXPECT_NEAR(out.tau_fb_M[0], -50 * 0.05, 1e-9);
  in.set_axis_lock = true;
  in.axis_lock = AxisLock::kX;
  for (int k = 1501; k <= 2000; ++k) {
    out = testing::step_two_way(core, in, fb, kDt * k);
    in.set_axis_lock = false;
  }
  EXPECT_EQ(core.axis_lock(), AxisLock::kX);
  EXPECT_EQ(out.decoupling.lock, AxisLock::kX);
  EXPECT_NEAR(out.reference.v_ref_Sref[0], 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(out.reference.v_ref_Sref[1], 0.0);
}

TEST(StationCoreDecoupling, MeterCountsArmedSegmentsOnly) {
  StationParams params;
  params.arm_ramp_s = 0.0;
  StationCore core(params);
  msgs::VehicleState vs = hold_state();
  StationInput in;
  in.vehicle_state = &vs;
  in.X_MH.p = Vec3(0, 0.05, 0.01);
  msgs::Feedback fb;
  for (int k = 0; k < 1000; ++k) {  // disarmed: nothing metered
    in.t = kDt * k;
    core.step(in);
  }
  EXPECT_EQ(core.coupling().summary().segments(), 0u);
  EXPECT_FALSE(core.coupling().in_segment());
  in.t = kDt * 1000;
  testing::arm_two_way(core, in, fb);
  vs.mode = msgs::Mode::kTrack;
  vs.anchor_id = core.anchor_id();
  for (int k = 1002; k < 3000; ++k) testing::step_two_way(core, in, fb, kDt * k);
  EXPECT_TRUE(core.coupling().in_segment());
  EXPECT_NEAR(core.coupling().live_ratio(), 0.2, 0.02);  // slew ramps both axes alike
  in.command = OperatorCommand::kDisarm;
  in.t = 3.0;
  core.step(in);
  EXPECT_EQ(core.coupling().summary().segments(), 1u);
  EXPECT_EQ(core.coupling().summary().axis(1).segments, 1u);
  EXPECT_NEAR(core.coupling().summary().axis(1).ratio_all_mean, 0.2, 0.02);
}

}  // namespace
}  // namespace teleop::station
