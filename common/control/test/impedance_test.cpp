// The impedance control law on a rigid-body plant: rendered dynamics match eq. (3), steady
// state under a constant external wrench is K_v^-1 tau_ext, saturation is applied.

#include "control/impedance.hpp"

#include <gtest/gtest.h>

namespace teleop::control {
namespace {

using math::exp_so3;
using math::Mat3;
using math::SE3;
using math::Vec3;
using math::Vec6;

// Rigid body at the CoM with gravity, semi-implicit Euler, attitude on SO(3).
struct Body {
  SE3 X_WS;
  Vec3 v_W = Vec3::Zero();
  Vec3 w_S = Vec3::Zero();
};

struct PlantModel {
  double mass = 4.5;
  Mat3 J = Vec3(0.3, 0.3, 0.3).asDiagonal();
  Vec3 g_W = Vec3(0, 0, -9.81);
};

// Returns [R^T dv_W; dw_S], the body acceleration the plant experienced.
Vec6 step_plant(const PlantModel& m, Body& b, const Vec6& u_S, const Vec6& wrench_ext_S, double dt) {
  const Vec3 f_W = b.X_WS.R * (u_S.head<3>() + wrench_ext_S.head<3>());
  const Vec3 dv_W = f_W / m.mass + m.g_W;
  const Vec3 dw_S =
      m.J.inverse() * (u_S.tail<3>() + wrench_ext_S.tail<3>() - b.w_S.cross(Vec3(m.J * b.w_S)));
  Vec6 acc;
  acc << b.X_WS.R.transpose() * dv_W, dw_S;
  b.v_W += dt * dv_W;
  b.w_S += dt * dw_S;
  b.X_WS.p += dt * b.v_W;
  b.X_WS.R = math::integrate_body(b.X_WS.R, b.w_S, dt);
  return acc;
}

TrackingError error_to(const Body& b, const SE3& X_ref) {
  return tracking_error<double>(b.X_WS.R, b.X_WS.p, b.v_W, b.w_S, X_ref.R, X_ref.p, Vec3::Zero(),
                                Vec3::Zero());
}

TEST(ImpedanceControl, PlantAccelerationEqualsTheRenderedImpedance) {
  ImpedanceParams p;
  p.force_limit_S = Vec3::Zero();  // no saturation for this check
  p.torque_limit_S = Vec3::Zero();
  p.M_v << 2, 3, 4, 0.1, 0.2, 0.5;  // deliberately unlike the plant
  const PlantModel plant;
  Body b;
  b.X_WS.R = exp_so3(Vec3(0.2, -0.1, 0.4));
  b.X_WS.p = Vec3(0.1, 0.2, -0.3);
  b.v_W = Vec3(0.3, -0.2, 0.1);
  b.w_S = Vec3(0.5, -0.4, 0.3);
  SE3 X_ref;
  const Vec6 tau_ext = (Vec6() << 3, -2, 1, 0.3, -0.2, 0.1).finished();
  const TrackingError e = error_to(b, X_ref);
  const ImpedanceOutput out = impedance_control(p, e, b.X_WS.R, b.w_S, tau_ext);
  const Vec6 acc = step_plant(plant, b, out.u_S, tau_ext, 1e-3);
  // Eq. (3) solved for the acceleration, computed here independently of the law.
  const Vec6 expected =
      (tau_ext - p.D_v.cwiseProduct(e.twist()) - p.K_v.cwiseProduct(e.pose())).cwiseQuotient(p.M_v);
  EXPECT_TRUE(acc.isApprox(expected, 1e-12)) << acc.transpose() << "\n" << expected.transpose();
  EXPECT_FALSE(out.saturated);
}

TEST(ImpedanceControl, SteadyStateUnderConstantExternalWrenchIsWrenchOverStiffness) {
  // Acceptance: impedance steady state under constant external force = F/K.
  const ImpedanceParams p;
  const PlantModel plant;
  Body b;
  const SE3 X_ref;  // hover at the origin
  const Vec6 tau_ext = (Vec6() << -8.0, 2.0, 4.0, 0.0, 0.2, -0.1).finished();
  const double dt = 1e-3;
  for (int i = 0; i < 15000; ++i) {
    // The external force is fixed in W here (a push from a wall); express it in S each step.
    Vec6 wrench_ext_S;
    wrench_ext_S << b.X_WS.R.transpose() * tau_ext.head<3>(), tau_ext.tail<3>();
    const ImpedanceOutput out =
        impedance_control(p, error_to(b, X_ref), b.X_WS.R, b.w_S, wrench_ext_S);
    step_plant(plant, b, out.u_S, wrench_ext_S, dt);
  }
  const TrackingError e = error_to(b, X_ref);
  Vec6 wrench_ext_S;
  wrench_ext_S << b.X_WS.R.transpose() * tau_ext.head<3>(), tau_ext.tail<3>();
  const Vec6 expected = wrench_ext_S.cwiseQuotient(p.K_v);
  EXPECT_TRUE(e.pose().isApprox(expected, 1e-6)) << e.pose().transpose() << "\n" << expected.transpose();
  EXPECT_LT(e.twist().norm(), 1e-6);
  // Sanity: -0.2 m along x for 8 N on 40 N/m, in world coordinates too (small attitude).
  EXPECT_NEAR(b.X_WS.p.x(), -0.2, 2e-3);
}

TEST(ImpedanceControl, HoversAgainstGravityWithoutError) {
  const ImpedanceParams p;
  Body b;
  b.X_WS.R = exp_so3(Vec3(0.3, 0.2, 0.0));
  const SE3 X_ref{b.X_WS.R, Vec3::Zero()};
  const ImpedanceOutput out =
      impedance_control(p, error_to(b, X_ref), b.X_WS.R, b.w_S, Vec6(Vec6::Zero()));
  // Pure gravity compensation: u_f_W = m g up.
  EXPECT_TRUE((b.X_WS.R * out.u_S.head<3>()).isApprox(Vec3(0, 0, 4.5 * 9.81), 1e-12));
  EXPECT_TRUE(out.u_S.tail<3>().isZero(1e-15));
}

TEST(ImpedanceControl, SaturatesPerAxisAndReportsIt) {
  ImpedanceParams p;
  p.force_limit_S = Vec3(10, 10, 100);
  p.torque_limit_S = Vec3(0.5, 0.5, 0.5);
  Body b;
  const SE3 X_ref{exp_so3(Vec3(0, 0, 1.0)), Vec3(5, 0, 0)};  // far away: huge spring force
  const ImpedanceOutput out =
      impedance_control(p, error_to(b, X_ref), b.X_WS.R, b.w_S, Vec6(Vec6::Zero()));
  EXPECT_TRUE(out.saturated);
  EXPECT_DOUBLE_EQ(out.u_S[0], 10.0);
  EXPECT_NEAR(out.u_S[2], 4.5 * 9.81, 1e-12);  // z under its limit, untouched
  EXPECT_DOUBLE_EQ(out.u_S[5], 0.5);
}

TEST(ImpedanceControl, WithoutFeedforwardThePlantInertiaShows) {
  ImpedanceParams p;
  p.external_wrench_feedforward = false;
  p.M_v << 1, 1, 1, 1, 1, 1;
  const PlantModel plant;
  Body b;
  b.X_WS.p = Vec3::Zero();
  const Vec6 tau_ext = (Vec6() << 9, 0, 0, 0, 0, 0).finished();
  const ImpedanceOutput out =
      impedance_control(p, error_to(b, SE3{}), b.X_WS.R, b.w_S, tau_ext);
  const Vec6 acc = step_plant(plant, b, out.u_S, tau_ext, 1e-3);
  EXPECT_NEAR(acc[0], 9.0 / 4.5, 1e-12);  // the plant's own mass, not M_v
}

}  // namespace
}  // namespace teleop::control
