#pragma once
// SO(3)/SE(3) on Eigen: the one header of aliases and Lie helpers of the project.
//
// Conventions, stated once here and used everywhere:
//   * Twists and wrenches are 6-vectors stacked [linear; angular] (the paper's order).
//   * Quaternions are stored [w, x, y, z] in messages; Eigen::Quaternion is used in code.
//   * A pose X_AB (rotation R_AB, translation p_AB_A) maps B coordinates to A.
//   * Names (monogram notation): X_AB is the pose of frame B in frame A, R_AB and q_AB its
//     rotation (matrix, quaternion), p_AB its translation (B's origin from A's, in A; the
//     expressed-in frame is dropped when it is A). Frames: W world, S vehicle body, Sref the
//     reference body frame, M and H the haptic device's base and handle. So the vehicle pose
//     is X_WS = (q_WS, p_WS) and its reference X_WSref = (q_WSref, p_WSref).
//   * Any other vector ends with the frame it is expressed in: v_W, w_S, u_S; a reference rate
//     given in Sref ends with _Sref (v_ref_Sref, w_ref_Sref), one given in S or W with _S, _W.
//   * The external (contact) wrench at the vehicle's CoM, in S, is wrench_ext_S everywhere:
//     message field, platform reading, simulator truth, recorded channel.
//   * Body-frame twists xi = [v_B; w_B] integrate on the right: X <- X exp(xi dt).
// Every function is templated on the scalar so the same code runs in the 1 kHz loop (double)
// and inside Ceres cost functors (ceres::Jet). Small-angle branches use Taylor series so
// values and derivatives stay finite at 0.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace teleop::math {

template <class S> using Vec3T = Eigen::Matrix<S, 3, 1>;
template <class S> using Vec6T = Eigen::Matrix<S, 6, 1>;
template <class S> using Mat3T = Eigen::Matrix<S, 3, 3>;
template <class S> using Mat6T = Eigen::Matrix<S, 6, 6>;
template <class S> using QuatT = Eigen::Quaternion<S>;

using Vec3 = Vec3T<double>;
using Vec4 = Eigen::Matrix<double, 4, 1>;
using Vec6 = Vec6T<double>;
using Mat3 = Mat3T<double>;
using Mat6 = Mat6T<double>;
using Quat = QuatT<double>;
using SO3 = Mat3;     // rotation matrix, orthonormal, det +1
using Twist = Vec6;   // [v; w]
using Wrench = Vec6;  // [f; tau]

// Rigid transform X_AB. Plain struct; composition and inverse below.
template <class S>
struct SE3T {
  Mat3T<S> R = Mat3T<S>::Identity();
  Vec3T<S> p = Vec3T<S>::Zero();
};
using SE3 = SE3T<double>;

// [w]x : the skew-symmetric matrix with hat(w) v = w x v.
template <class S>
Mat3T<S> hat(const Vec3T<S>& w) {
  Mat3T<S> m;
  m << S(0), -w.z(), w.y(),
       w.z(), S(0), -w.x(),
       -w.y(), w.x(), S(0);
  return m;
}

// Inverse of hat, applied to the skew part of any matrix: vee(M) = vee((M - M^T)/2).
template <class S>
Vec3T<S> vee(const Mat3T<S>& m) {
  return Vec3T<S>(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * S(0.5);
}

// Rodrigues: exp([w]x). Exact for every angle; Taylor series below 1e-4 rad.
template <class S>
Mat3T<S> exp_so3(const Vec3T<S>& w) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = w.squaredNorm();
  const Mat3T<S> W = hat(w);
  S a, b;  // sin(t)/t, (1 - cos t)/t^2
  if (theta2 < S(1e-8)) {
    a = S(1) - theta2 / S(6) + theta2 * theta2 / S(120);
    b = S(0.5) - theta2 / S(24) + theta2 * theta2 / S(720);
  } else {
    const S theta = sqrt(theta2);
    a = sin(theta) / theta;
    b = (S(1) - cos(theta)) / theta2;
  }
  return Mat3T<S>::Identity() + a * W + b * W * W;
}

// log: SO(3) -> R^3 with |result| in [0, pi]. Robust near 0 (series) and near pi (axis
// from the symmetric part, sign from the skew part).
template <class S>
Vec3T<S> log_so3(const Mat3T<S>& R) {
  using std::acos;
  using std::atan2;
  using std::sqrt;
  const S cos_theta = (R.trace() - S(1)) * S(0.5);
  const Vec3T<S> v = vee(R);  // sin(theta) * axis
  const S sin_theta = v.norm();
  if (cos_theta > S(1) - S(1e-6)) {
    // theta small: theta/sin(theta) ~ 1 + theta^2/6
    return v * (S(1) + sin_theta * sin_theta / S(6));
  }
  if (cos_theta < S(-1) + S(1e-6) || sin_theta < S(1e-6)) {
    // Near pi: the symmetric part is cos(t) I + (1 - cos t) a a^T, so B below is exactly
    // (1 - cos t) a a^T. (R + I)/2 would also carry the skew part, of size sin(t), which
    // biases the axis by O(pi - t). Take the column of the largest diagonal for the axis.
    const Mat3T<S> B = (R + R.transpose()) * S(0.5) - cos_theta * Mat3T<S>::Identity();
    int i = 0;
    if (B(1, 1) > B(i, i)) i = 1;
    if (B(2, 2) > B(i, i)) i = 2;
    Vec3T<S> axis = B.col(i) / sqrt(B(i, i));
    axis.normalize();
    const S theta = atan2(sin_theta, cos_theta);
    if (axis.dot(v) < S(0)) axis = -axis;  // keep the direction the skew part indicates
    return axis * theta;
  }
  const S theta = atan2(sin_theta, cos_theta);
  return v * (theta / sin_theta);
}

// Left Jacobian of SO(3), V in exp_se3: p = V(w) v.
template <class S>
Mat3T<S> left_jacobian_so3(const Vec3T<S>& w) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = w.squaredNorm();
  const Mat3T<S> W = hat(w);
  S b, c;  // (1 - cos t)/t^2, (t - sin t)/t^3
  if (theta2 < S(1e-8)) {
    b = S(0.5) - theta2 / S(24);
    c = S(1) / S(6) - theta2 / S(120);
  } else {
    const S theta = sqrt(theta2);
    b = (S(1) - cos(theta)) / theta2;
    c = (theta - sin(theta)) / (theta2 * theta);
  }
  return Mat3T<S>::Identity() + b * W + c * W * W;
}

// exp: se(3) -> SE(3) for xi = [v; w].
template <class S>
SE3T<S> exp_se3(const Vec6T<S>& xi) {
  SE3T<S> X;
  const Vec3T<S> v = xi.template head<3>();
  const Vec3T<S> w = xi.template tail<3>();
  X.R = exp_so3<S>(w);
  X.p = left_jacobian_so3<S>(w) * v;
  return X;
}

template <class S>
Vec6T<S> log_se3(const SE3T<S>& X) {
  const Vec3T<S> w = log_so3<S>(X.R);
  Vec6T<S> xi;
  xi.template head<3>() = left_jacobian_so3<S>(w).inverse() * X.p;
  xi.template tail<3>() = w;
  return xi;
}

template <class S>
SE3T<S> compose(const SE3T<S>& A, const SE3T<S>& B) {
  return SE3T<S>{A.R * B.R, A.R * B.p + A.p};
}

template <class S>
SE3T<S> inverse(const SE3T<S>& X) {
  const Mat3T<S> Rt = X.R.transpose();
  return SE3T<S>{Rt, -Rt * X.p};
}

// X <- X exp(xi dt) for a body-frame twist xi = [v_B; w_B] held constant over dt.
template <class S>
SE3T<S> integrate_body(const SE3T<S>& X, const Vec6T<S>& xi_B, S dt) {
  return compose(X, exp_se3<S>(Vec6T<S>(xi_B * dt)));
}

// R <- R exp(w dt) for a body angular rate.
template <class S>
Mat3T<S> integrate_body(const Mat3T<S>& R, const Vec3T<S>& w_B, S dt) {
  return R * exp_so3<S>(Vec3T<S>(w_B * dt));
}

// Paper eq. (5): e_R = 1/2 (R_ref^T R - R^T R_ref)^vee, expressed in S.
template <class S>
Vec3T<S> attitude_error(const Mat3T<S>& R, const Mat3T<S>& R_ref) {
  const Mat3T<S> M = R_ref.transpose() * R - R.transpose() * R_ref;
  return Vec3T<S>(M(2, 1), M(0, 2), M(1, 0)) * S(0.5);
}

// Re-orthonormalise a rotation that has drifted numerically (closest rotation, via quaternion).
template <class S>
Mat3T<S> orthonormalize(const Mat3T<S>& R) {
  return QuatT<S>(R).normalized().toRotationMatrix();
}

// [w,x,y,z] array <-> rotation.
template <class Array4>
Quat quat_from_wxyz(const Array4& q) {
  return Quat(q[0], q[1], q[2], q[3]);
}
template <class Array4>
void quat_to_wxyz(const Quat& q, Array4& out) {
  out[0] = q.w();
  out[1] = q.x();
  out[2] = q.y();
  out[3] = q.z();
}

}  // namespace teleop::math
