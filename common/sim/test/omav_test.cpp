#include <gtest/gtest.h>

#include "sim/omav.hpp"

namespace teleop::sim {
namespace {

constexpr double kDt = 1e-3;

TEST(Omav, IdealImpedanceSettlesAtForceOverStiffness) {
  const OmavParams p;  // kIdealImpedance by default
  Omav omav(p, OmavState{});
  Wrench tau_ext;
  tau_ext << 6.0, -3.0, 2.0, 0.3, -0.2, 0.1;
  const math::SE3 X_ref;  // hold the origin
  for (int k = 0; k < 20000; ++k) {
    const control::TrackingError e =
        tracking_error(omav.state(), X_ref, Vec3::Zero(), Vec3::Zero());
    omav.step(kDt, Wrench::Zero(), tau_ext, e);
  }
  const control::TrackingError e = tracking_error(omav.state(), X_ref, Vec3::Zero(), Vec3::Zero());
  const Vec6 expected = tau_ext.cwiseQuotient(p.K_v);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(e.pose()[i], expected[i], 1e-6) << i;
  EXPECT_LT(e.twist().norm(), 1e-6);
  // e_p is in S, the displacement in W: they agree only through R; check the world one too.
  EXPECT_NEAR((omav.state().X_WS.R * e.e_p - omav.state().X_WS.p).norm(), 0.0, 1e-9);
}

TEST(Omav, IdealImpedanceTracksAConstantRateReference) {
  Omav omav(OmavParams{}, OmavState{});
  const Vec3 v_ref_W(0.3, 0.0, -0.1);
  const Vec3 w_ref_Sref(0.0, 0.0, 0.2);
  math::SE3 X_ref;
  for (int k = 0; k < 15000; ++k) {
    const control::TrackingError e = tracking_error(omav.state(), X_ref, v_ref_W, w_ref_Sref);
    omav.step(kDt, Wrench::Zero(), Wrench::Zero(), e);
    X_ref.p += kDt * v_ref_W;
    X_ref.R = math::integrate_body<double>(X_ref.R, w_ref_Sref, kDt);
  }
  EXPECT_LT((omav.state().X_WS.p - X_ref.p).norm(), 1e-3);
  EXPECT_LT(math::log_so3<double>(math::Mat3(X_ref.R.transpose() * omav.state().X_WS.R)).norm(),
            1e-3);
  EXPECT_NEAR(omav.state().v_W.x(), 0.3, 1e-4);
}

TEST(Omav, RigidBodySaturationLimitsAcceleration) {
  OmavParams p;
  p.model = OmavParams::kRigidBody;
  Omav omav(p, OmavState{});
  Wrench u;
  u << 1000.0, -1000.0, 10.0, 0.0, 0.0, 100.0;
  omav.step(kDt, u, Wrench::Zero(), control::TrackingError{});
  EXPECT_TRUE(omav.saturated());
  EXPECT_DOUBLE_EQ(omav.applied_u_S()[0], p.wrench_max[0]);
  EXPECT_DOUBLE_EQ(omav.applied_u_S()[1], -p.wrench_max[1]);
  EXPECT_DOUBLE_EQ(omav.applied_u_S()[2], 10.0);
  EXPECT_DOUBLE_EQ(omav.applied_u_S()[5], p.wrench_max[5]);
  EXPECT_NEAR(omav.state().v_W.x() / kDt, p.wrench_max[0] / p.mass_kg, 1e-9);
  EXPECT_NEAR(omav.state().v_W.y() / kDt, -p.wrench_max[1] / p.mass_kg, 1e-9);
  EXPECT_NEAR(omav.state().v_W.z() / kDt, 10.0 / p.mass_kg, 1e-9);
  EXPECT_NEAR(omav.state().w_S.z() / kDt, p.wrench_max[5] / p.inertia_diag_kgm2.z(), 1e-9);

  // An external wrench is not saturated: a big contact force overwhelms the actuators.
  Omav pushed(p, OmavState{});
  Wrench f_ext = Wrench::Zero();
  f_ext[0] = -80.0;
  Wrench u_back = Wrench::Zero();
  u_back[0] = 80.0;  // the controller asks to cancel it, gets only wrench_max
  pushed.step(kDt, u_back, f_ext, control::TrackingError{});
  EXPECT_LT(pushed.state().v_W.x(), 0.0);

  Omav gentle(p, OmavState{});
  Wrench small = Wrench::Zero();
  small[3] = 0.5;
  gentle.step(kDt, small, Wrench::Zero(), control::TrackingError{});
  EXPECT_FALSE(gentle.saturated());
  EXPECT_EQ(gentle.applied_u_S(), small);
}

TEST(Omav, RigidBodyKeepsMomentumWithoutInput) {
  OmavParams p;
  p.model = OmavParams::kRigidBody;
  OmavState s0;
  s0.v_W = Vec3(0.1, 0.2, 0.0);
  s0.w_S = Vec3(0.0, 0.0, 0.5);  // spin about a principal axis: stays constant
  Omav omav(p, s0);
  for (int k = 0; k < 2000; ++k) {
    omav.step(kDt, Wrench::Zero(), Wrench::Zero(), control::TrackingError{});
  }
  EXPECT_NEAR((omav.state().X_WS.p - 2.0 * s0.v_W).norm(), 0.0, 1e-12);
  EXPECT_NEAR((omav.state().w_S - s0.w_S).norm(), 0.0, 1e-12);
  EXPECT_NEAR(math::log_so3<double>(omav.state().X_WS.R).z(), 1.0, 1e-9);
}

}  // namespace
}  // namespace teleop::sim
