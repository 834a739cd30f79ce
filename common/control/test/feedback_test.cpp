// Eq. (10)-(12) feedback generation, and recentering with the eq. (2) haptic arm model.

#include "control/feedback.hpp"
#include "control/models.hpp"

#include <gtest/gtest.h>

namespace teleop::control {
namespace {

using math::exp_so3;
using math::Twist;

TEST(Recentering, IsASpringTowardIdle) {
  FeedbackParams p;
  SE3 X_MH;
  X_MH.p = Vec3(0.1, -0.02, 0.0);
  X_MH.R = exp_so3(Vec3(0, 0.3, 0));
  const Wrench w = recentering_wrench(p.K_rec, X_MH);
  EXPECT_TRUE(w.head<3>().isApprox(Vec3(-5.0, 1.0, 0.0), 1e-14));
  EXPECT_NEAR(w[4], -2.0 * std::sin(0.3), 1e-14);
  EXPECT_NEAR(w[3], 0.0, 1e-15);
  EXPECT_TRUE(recentering_wrench(p.K_rec, SE3{}).isZero(0.0));
}

// Acceptance: the recentering spring brings a released handle back to idle under the
// paper's admittance (Table I), with tau_H = 0.
TEST(Recentering, ReturnsAReleasedHandleToIdle) {
  const FeedbackParams p;
  const Vec6 M_adm = (Vec6() << 10, 10, 10, 1, 1, 1).finished();
  const Vec6 D_adm = (Vec6() << 5, 5, 5, 1, 1, 1).finished();
  SE3 X_MH;
  X_MH.p = Vec3(0.08, -0.05, 0.03);
  X_MH.R = exp_so3(Vec3(0.3, -0.2, 0.25));
  Twist V_H = Twist::Zero();
  const double dt = 1e-3;
  for (int i = 0; i < 40000; ++i) {
    // The spring acts in M; the admittance integrates in H: rotate into H first.
    const Wrench tau_M = recentering_wrench(p.K_rec, X_MH);
    Wrench tau_H_frame;
    tau_H_frame << X_MH.R.transpose() * tau_M.head<3>(), X_MH.R.transpose() * tau_M.tail<3>();
    const Twist dV = admittance_acceleration<double>(M_adm, D_adm, V_H, Wrench::Zero(), tau_H_frame);
    V_H += dt * dV;
    X_MH = math::integrate_body(X_MH, V_H, dt);
  }
  EXPECT_LT(X_MH.p.norm(), 1e-3);
  EXPECT_LT(math::log_so3(X_MH.R).norm(), 1e-3);
  EXPECT_LT(V_H.norm(), 1e-3);
}

TEST(Interaction, ToolTipForceProducesRCrossFTorque) {
  // Acceptance: interaction torque = r_ST x f_c for a force at the tool tip.
  const Vec3 r_ST(0.6, 0.0, 0.0);
  // Friction along +z_S at the tip (sliding down): torque about y_S = r_x f_z * (-1) = -0.6 * 4.
  const Wrench w = tool_wrench_to_com<double>(Vec3(-10.0, 0.0, 4.0), Vec3::Zero(), r_ST);
  EXPECT_TRUE(w.head<3>().isApprox(Vec3(-10, 0, 4)));
  EXPECT_NEAR(w[3], 0.0, 1e-15);
  EXPECT_NEAR(w[4], -0.6 * 4.0, 1e-15);
  EXPECT_NEAR(w[5], 0.0, 1e-15);
  // General offset and a tool torque: tau = tau_T + r x f component by component.
  const Vec3 r(0.6, 0.1, -0.05), f(1.0, -2.0, 3.0), t(0.1, 0.2, 0.3);
  const Wrench g = tool_wrench_to_com<double>(f, t, r);
  EXPECT_NEAR(g[3], 0.1 + (r.y() * f.z() - r.z() * f.y()), 1e-15);
  EXPECT_NEAR(g[4], 0.2 + (r.z() * f.x() - r.x() * f.z()), 1e-15);
  EXPECT_NEAR(g[5], 0.3 + (r.x() * f.y() - r.y() * f.x()), 1e-15);
  // A push along the tool axis makes no torque.
  EXPECT_TRUE(tool_wrench_to_com<double>(Vec3(-7, 0, 0), Vec3::Zero(), r_ST).tail<3>().isZero(0.0));
}

TEST(FeedbackWrench, SumsPartsAppliesGainAndClamps) {
  FeedbackParams p;
  p.force_limit_M = Vec3::Constant(10.0);
  p.torque_limit_M = Vec3::Constant(1.0);
  SE3 X_MH;
  X_MH.p = Vec3(0.1, 0, 0);  // recentering -5 N along x
  Wrench ext;
  ext << -8, 3, 0, 0, -2.5, 0.5;
  const FeedbackWrenches full = feedback_wrench(p, X_MH, ext, 1.0);
  EXPECT_TRUE(full.recentering_M.isApprox((Wrench() << -5, 0, 0, 0, 0, 0).finished()));
  EXPECT_TRUE(full.interaction_M.isApprox(ext));
  EXPECT_TRUE(full.total_M.isApprox((Wrench() << -10, 3, 0, 0, -1, 0.5).finished()));
  const FeedbackWrenches half = feedback_wrench(p, X_MH, ext, 0.5);
  EXPECT_TRUE(half.interaction_M.isApprox(0.5 * ext));
  EXPECT_TRUE(half.total_M.isApprox((Wrench() << -9, 1.5, 0, 0, -1, 0.25).finished()));
  p.recentering_enabled = false;
  EXPECT_TRUE(feedback_wrench(p, X_MH, ext, 0.0).total_M.isZero(0.0));
}

TEST(ClampWrench, PerAxisAndDisabledByNonPositiveLimit) {
  Wrench w;
  w << 5, -5, 1, 2, -2, 0.5;
  const Wrench c = clamp_wrench(w, Vec3(3, 3, 0), Vec3(1, 1, 1));
  EXPECT_TRUE(c.isApprox((Wrench() << 3, -3, 1, 1, -1, 0.5).finished()));
}

}  // namespace
}  // namespace teleop::control
