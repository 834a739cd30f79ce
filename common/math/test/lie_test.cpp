// Property tests for the SO(3)/SE(3) helpers (STYLE #5): every primitive is checked at the
// identity, at tiny (1e-8) elements, at random elements and near the cut locus (pi).

#include "math/lie.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

namespace teleop::math {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Fixed seed: reproducible samples that still cover all directions and magnitudes.
std::vector<Vec3> sample_rotation_vectors() {
  std::vector<Vec3> out;
  out.push_back(Vec3::Zero());
  out.push_back(Vec3(1e-8, 0, 0));
  out.push_back(Vec3(0, -1e-8, 2e-8));
  out.push_back(Vec3(1e-5, 3e-5, -2e-5));  // inside the Taylor branch of exp/log
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, kPi - 1e-3);
  for (int i = 0; i < 200; ++i) {
    Vec3 axis(unit(rng), unit(rng), unit(rng));
    if (axis.norm() < 1e-3) continue;
    out.push_back(axis.normalized() * angle(rng));
  }
  return out;
}

// Near pi the rotation vector is ambiguous in sign only at exactly pi; below it, log must
// return the same vector.
std::vector<Vec3> near_pi_rotation_vectors() {
  std::vector<Vec3> out;
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, -2, 0.5)}) {
    for (double eps : {1e-3, 1e-5, 1e-7}) {
      out.push_back(axis.normalized() * (kPi - eps));
    }
  }
  return out;
}

Mat3 random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Quat(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

TEST(Hat, VeeOfHatIsIdentityAndHatIsCrossProduct) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 w(n(rng), n(rng), n(rng));
    const Vec3 v(n(rng), n(rng), n(rng));
    EXPECT_TRUE(vee(hat(w)).isApprox(w, 1e-15)) << w.transpose();
    EXPECT_TRUE((hat(w) * v).isApprox(w.cross(v), 1e-14));
    EXPECT_TRUE((hat(w) + hat(w).transpose()).isZero(0.0));
  }
}

TEST(So3, ExpIsARotation) {
  for (const Vec3& w : sample_rotation_vectors()) {
    const Mat3 R = exp_so3(w);
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12)) << w.transpose();
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

TEST(So3, ExpAgreesWithAngleAxis) {
  for (const Vec3& w : sample_rotation_vectors()) {
    const double theta = w.norm();
    if (theta < 1e-12) continue;
    const Mat3 expected = Eigen::AngleAxisd(theta, w / theta).toRotationMatrix();
    EXPECT_TRUE(exp_so3(w).isApprox(expected, 1e-12)) << w.transpose();
  }
}

TEST(So3, LogOfExpRoundTrip) {
  for (const Vec3& w : sample_rotation_vectors()) {
    const Vec3 back = log_so3(exp_so3(w));
    EXPECT_LT((back - w).norm(), 1e-10 * (1.0 + w.norm())) << w.transpose();
  }
}

TEST(So3, LogOfExpRoundTripNearPi) {
  for (const Vec3& w : near_pi_rotation_vectors()) {
    const Vec3 back = log_so3(exp_so3(w));
    // Accuracy near pi degrades like eps of the symmetric-part extraction; 1e-6 rad is
    // far below anything the controllers can resolve.
    EXPECT_LT((back - w).norm(), 1e-6) << "w = " << w.transpose() << " back = " << back.transpose();
  }
}

TEST(So3, LogAtExactlyPiReturnsAValidRotationVector) {
  for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)}) {
    const Mat3 R = exp_so3(Vec3(axis.normalized() * kPi));
    const Vec3 w = log_so3(R);
    EXPECT_NEAR(w.norm(), kPi, 1e-9);
    EXPECT_TRUE(exp_so3(w).isApprox(R, 1e-9));
  }
}

TEST(So3, ExpOfLogRoundTripOnRandomRotations) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Mat3 R = random_rotation(rng);
    const Vec3 w = log_so3(R);
    EXPECT_LE(w.norm(), kPi + 1e-12);
    EXPECT_TRUE(exp_so3(w).isApprox(R, 1e-10));
  }
  EXPECT_TRUE(log_so3(Mat3(Mat3::Identity())).isZero(0.0));
}

TEST(So3, ExpOfOppositeIsInverse) {
  for (const Vec3& w : sample_rotation_vectors()) {
    EXPECT_TRUE((exp_so3(w) * exp_so3(Vec3(-w))).isIdentity(1e-12));
  }
}

TEST(So3, LogDerivativeAtIdentityMatchesCentralDifferences) {
  // d/dt log(exp(t w)) = w: checks the Taylor branch joins the exact one smoothly.
  const Vec3 w(0.3, -0.2, 0.5);
  for (double t0 : {0.0, 1e-6, 0.5, 2.0}) {
    const double h = 1e-6;
    const Vec3 d = (log_so3(exp_so3(Vec3(w * (t0 + h)))) - log_so3(exp_so3(Vec3(w * (t0 - h))))) /
                   (2 * h);
    EXPECT_TRUE(d.isApprox(w, 1e-6)) << "t0 = " << t0 << " d = " << d.transpose();
  }
}

TEST(Se3, ComposeWithInverseIsIdentity) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    const SE3 X{random_rotation(rng), Vec3(n(rng), n(rng), n(rng))};
    const SE3 a = compose(X, inverse(X));
    const SE3 b = compose(inverse(X), X);
    EXPECT_TRUE(a.R.isIdentity(1e-12));
    EXPECT_TRUE(a.p.isZero(1e-12));
    EXPECT_TRUE(b.R.isIdentity(1e-12));
    EXPECT_TRUE(b.p.isZero(1e-12));
  }
}

TEST(Se3, ComposeIsAssociativeAndActsOnPoints) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  const SE3 A{random_rotation(rng), Vec3(n(rng), n(rng), n(rng))};
  const SE3 B{random_rotation(rng), Vec3(n(rng), n(rng), n(rng))};
  const SE3 C{random_rotation(rng), Vec3(n(rng), n(rng), n(rng))};
  const SE3 l = compose(compose(A, B), C);
  const SE3 r = compose(A, compose(B, C));
  EXPECT_TRUE(l.R.isApprox(r.R, 1e-12));
  EXPECT_TRUE(l.p.isApprox(r.p, 1e-12));
  const Vec3 q_C(0.1, 0.2, -0.3);
  const SE3 AB = compose(A, B);
  EXPECT_TRUE((AB.R * q_C + AB.p).isApprox(A.R * (B.R * q_C + B.p) + A.p, 1e-12));
}

TEST(Se3, LogOfExpRoundTrip) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Vec3> ws = sample_rotation_vectors();
  for (const Vec3& w : near_pi_rotation_vectors()) ws.push_back(w);
  for (const Vec3& w : ws) {
    Vec6 xi;
    xi << n(rng), n(rng), n(rng), w;
    const Vec6 back = log_se3(exp_se3(xi));
    // Near pi the left Jacobian is ill-conditioned in the translation part; scale tolerance.
    const double tol = (kPi - w.norm() < 1e-2) ? 1e-3 : 1e-9;
    EXPECT_LT((back - xi).norm(), tol) << xi.transpose() << " -> " << back.transpose();
  }
  const Vec6 tiny = (Vec6() << 1e-8, -1e-8, 2e-8, 1e-8, 0, -1e-8).finished();
  EXPECT_LT((log_se3(exp_se3(tiny)) - tiny).norm(), 1e-20);
  EXPECT_TRUE(log_se3(SE3{}).isZero(0.0));
}

TEST(Se3, ExpOfPureTranslationAndPureRotation) {
  const Vec6 trans = (Vec6() << 1, 2, 3, 0, 0, 0).finished();
  const SE3 Xt = exp_se3(trans);
  EXPECT_TRUE(Xt.R.isIdentity(0.0));
  EXPECT_TRUE(Xt.p.isApprox(Vec3(1, 2, 3)));
  const Vec6 rot = (Vec6() << 0, 0, 0, 0, 0, kPi / 2).finished();
  const SE3 Xr = exp_se3(rot);
  EXPECT_TRUE(Xr.p.isZero(0.0));
  EXPECT_TRUE((Xr.R * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
}

TEST(Se3, IntegrateBodyOfConstantTwistEqualsExp) {
  // A constant body twist integrated in many small steps must land exactly on exp(xi t):
  // the exponential map composes (exp(a xi) exp(b xi) = exp((a+b) xi)), unlike Euler steps.
  const Vec6 xi = (Vec6() << 0.4, -0.1, 0.2, 0.3, 0.5, -0.7).finished();
  const double dt = 1e-3;
  const int steps = 2000;
  SE3 X;
  for (int i = 0; i < steps; ++i) X = integrate_body(X, xi, dt);
  const SE3 expected = exp_se3(Vec6(xi * (dt * steps)));
  EXPECT_TRUE(X.R.isApprox(expected.R, 1e-11));
  EXPECT_TRUE(X.p.isApprox(expected.p, 1e-11));
  // The SO(3) overload must agree with the rotational part.
  Mat3 R = Mat3::Identity();
  for (int i = 0; i < steps; ++i) R = integrate_body(R, Vec3(xi.tail<3>()), dt);
  EXPECT_TRUE(R.isApprox(expected.R, 1e-11));
}

TEST(Se3, IntegrateBodyStartsFromTheGivenPose) {
  std::mt19937 rng(6);
  const SE3 X0{random_rotation(rng), Vec3(1, -2, 3)};
  const Vec6 xi = (Vec6() << 1, 0, 0, 0, 0, 0).finished();
  const SE3 X1 = integrate_body(X0, xi, 0.5);
  // Body-frame velocity along x_B moves the origin along the body's x axis in A.
  EXPECT_TRUE((X1.p - X0.p).isApprox(X0.R.col(0) * 0.5, 1e-12));
  EXPECT_TRUE(X1.R.isApprox(X0.R, 1e-15));
}

TEST(AttitudeError, ZeroWhenAlignedAndSmallAngleMatchesLog) {
  std::mt19937 rng(8);
  const Mat3 R_ref = random_rotation(rng);
  EXPECT_TRUE(attitude_error(R_ref, R_ref).isZero(1e-15));
  // R = R_ref exp(d): for small d, e_R ~ d (error expressed in S, pointing from ref to R).
  const Vec3 d(1e-4, -2e-4, 3e-4);
  const Mat3 R = R_ref * exp_so3(d);
  EXPECT_TRUE(attitude_error(R, R_ref).isApprox(d, 1e-6));
  // Large angle: |e_R| = sin(theta) along the axis (eq. 5 is the skew part, not the log).
  const Vec3 big(0, 0, 2.0);
  const Vec3 e = attitude_error(Mat3(R_ref * exp_so3(big)), R_ref);
  EXPECT_TRUE(e.isApprox(Vec3(0, 0, std::sin(2.0)), 1e-12));
  // Antisymmetric in its arguments.
  EXPECT_TRUE(attitude_error(R_ref, R).isApprox(-attitude_error(R, R_ref), 1e-12));
}

TEST(Orthonormalize, RestoresARotation) {
  Mat3 R = exp_so3(Vec3(0.3, 0.2, -0.1));
  R(0, 1) += 1e-6;
  const Mat3 Q = orthonormalize(R);
  EXPECT_TRUE((Q.transpose() * Q).isIdentity(1e-12));
  EXPECT_TRUE(Q.isApprox(R, 1e-5));
}

TEST(Quaternion, WxyzRoundTrip) {
  const Quat q = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).normalized();
  std::array<double, 4> a{};
  quat_to_wxyz(q, a);
  EXPECT_DOUBLE_EQ(a[0], q.w());
  EXPECT_DOUBLE_EQ(a[3], q.z());
  const Quat back = quat_from_wxyz(a);
  EXPECT_TRUE(back.coeffs().isApprox(q.coeffs()));
}

}  // namespace
}  // namespace teleop::math
