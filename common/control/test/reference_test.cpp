// Eq. (8)-(9) reference generation: mapping, limits, and exact SE(3) integration.

#include "control/reference.hpp"

#include <gtest/gtest.h>

namespace teleop::control {
namespace {

using math::exp_so3;
using math::Mat3;

RateControlParams unlimited() {
  RateControlParams p;
  p.v_ref_limit_Sref = Vec3::Constant(100.0);
  p.w_ref_limit_Sref = Vec3::Constant(100.0);
  p.a_ref_limit_Sref = Vec3::Zero();  // disabled
  p.alpha_ref_limit_Sref = Vec3::Zero();
  return p;
}

TEST(RateControlCommand, MapsHandleOffsetAndSkewPart) {
  RateControlParams p;
  p.v_max = 2.0;
  p.w_max = 0.5;
  SE3 X_MH;
  X_MH.p = Vec3(0.1, -0.05, 0.02);
  const Vec3 phi(0.0, 0.0, 0.4);
  X_MH.R = exp_so3(phi);
  const Twist xi = rate_control_command(p, X_MH);
  EXPECT_TRUE(xi.head<3>().isApprox(Vec3(0.2, -0.1, 0.04), 1e-15));
  // 1/2 (R - R^T)^vee = sin(|phi|) axis for a rotation about z.
  EXPECT_NEAR(xi[5], 0.5 * std::sin(0.4), 1e-15);
  EXPECT_NEAR(xi[3], 0.0, 1e-15);
  EXPECT_NEAR(xi[4], 0.0, 1e-15);
  EXPECT_TRUE(rate_control_command(p, SE3{}).isZero(0.0));
}

TEST(StepReference, ConstantHandleRotationGivesExponentialAttitude) {
  // Acceptance: R_ref(t) = R_0 exp(w t) for a constant handle rotation.
  const RateControlParams p = unlimited();
  SE3 X_MH;
  X_MH.R = exp_so3(Vec3(0.1, -0.2, 0.3));
  const Twist xi = rate_control_command(p, X_MH);
  ReferenceState ref;
  ref.X_WSref.R = exp_so3(Vec3(0.5, 1.0, -0.3));
  ref.X_WSref.p = Vec3(1, 2, 3);
  const Mat3 R_0 = ref.X_WSref.R;
  const double dt = 1e-3;
  const int steps = 3000;
  for (int i = 0; i < steps; ++i) ref = step_reference(p, ref, xi, dt);
  const Vec3 w = xi.tail<3>();
  EXPECT_TRUE(ref.X_WSref.R.isApprox(R_0 * exp_so3(Vec3(w * (steps * dt))), 1e-11));
  EXPECT_TRUE(ref.X_WSref.p.isApprox(Vec3(1, 2, 3), 1e-15));  // no translation commanded
  EXPECT_TRUE(ref.w_ref_Sref.isApprox(w, 1e-15));
}

TEST(StepReference, BodyFrameVelocityFollowsTheRotatingReference) {
  // Constant body twist (v along x, w about z): the reference flies a circle of radius
  // |v|/|w| in W, which only an on-manifold integration reproduces exactly.
  const RateControlParams p = unlimited();
  Twist xi = Twist::Zero();
  xi[0] = 0.5;
  xi[5] = 0.25;
  ReferenceState ref;
  const double dt = 1e-3;
  const int steps = 4000;
  for (int i = 0; i < steps; ++i) ref = step_reference(p, ref, xi, dt);
  const double r = 0.5 / 0.25;
  const double th = 0.25 * steps * dt;
  EXPECT_TRUE(ref.X_WSref.p.isApprox(Vec3(r * std::sin(th), r * (1 - std::cos(th)), 0), 1e-10));
}

TEST(StepReference, ClampsEachAxisIndependently) {
  RateControlParams p = unlimited();
  p.v_ref_limit_Sref = Vec3(0.3, 0.4, 0.5);
  p.w_ref_limit_Sref = Vec3(0.1, 0.2, 0.3);
  Twist xi;
  xi << 10, -10, 0.2, -5, 0.05, 5;
  const ReferenceState ref = step_reference(p, ReferenceState{}, xi, 1e-3);
  EXPECT_TRUE(ref.v_ref_Sref.isApprox(Vec3(0.3, -0.4, 0.2)));
  EXPECT_TRUE(ref.w_ref_Sref.isApprox(Vec3(-0.1, 0.05, 0.3)));
}

TEST(StepReference, RateLimitRampsAStepCommand) {
  RateControlParams p = unlimited();
  p.a_ref_limit_Sref = Vec3(2.0, 2.0, 2.0);
  p.alpha_ref_limit_Sref = Vec3(1.0, 1.0, 1.0);
  Twist xi;
  xi << 0.5, 0, -0.1, 0, 0.4, 0;
  ReferenceState ref;
  const double dt = 1e-3;
  double max_dv = 0.0;
  double max_dw = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const ReferenceState next = step_reference(p, ref, xi, dt);
    max_dv = std::max(max_dv, (next.v_ref_Sref - ref.v_ref_Sref).cwiseAbs().maxCoeff() / dt);
    max_dw = std::max(max_dw, (next.w_ref_Sref - ref.w_ref_Sref).cwiseAbs().maxCoeff() / dt);
    if (i == 99) {  // t = 0.1 s: x still ramping (0.2 of 0.5), z already there (0.1)
      EXPECT_NEAR(next.v_ref_Sref.x(), 0.2, 1e-9);
      EXPECT_NEAR(next.v_ref_Sref.z(), -0.1, 1e-12);
      EXPECT_NEAR(next.w_ref_Sref.y(), 0.1, 1e-9);
    }
    ref = next;
  }
  EXPECT_LE(max_dv, 2.0 + 1e-9);
  EXPECT_LE(max_dw, 1.0 + 1e-9);
  // After 1 s both reached their targets (0.25 s and 0.4 s of ramp).
  EXPECT_TRUE(ref.v_ref_Sref.isApprox(Vec3(0.5, 0, -0.1), 1e-12));
  EXPECT_NEAR(ref.w_ref_Sref.y(), 0.4, 1e-12);
}

TEST(StepReference, ReleasedHandleStopsTheReference) {
  const RateControlParams p;  // defaults, with rate limits
  ReferenceState ref;
  ref.v_ref_Sref = Vec3(0.5, 0, 0);
  ref.w_ref_Sref = Vec3(0, 0, 0.5);
  for (int i = 0; i < 1000; ++i) ref = step_reference(p, ref, Twist::Zero(), 1e-3);
  EXPECT_TRUE(ref.v_ref_Sref.isZero(0.0));
  EXPECT_TRUE(ref.w_ref_Sref.isZero(0.0));
  const SE3 X = ref.X_WSref;
  ref = step_reference(p, ref, Twist::Zero(), 1e-3);
  EXPECT_TRUE(ref.X_WSref.p.isApprox(X.p, 1e-15));
}

}  // namespace
}  // namespace teleop::control
