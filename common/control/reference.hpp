#pragma once
// Paper eq. (8)-(9): SE(3) rate-control reference generation on the station. The handle's
// displacement from its idle pose M is read as a body-frame twist command for the vehicle,
// clamped per axis in magnitude and in rate of change, and integrated on SE(3) with the
// exponential map (X_ref <- X_ref exp(xi dt)), never with Euler steps on the rotation.

#include "math/lie.hpp"

namespace teleop::control {

using math::SE3;
using math::Twist;
using math::Vec3;

struct RateControlParams {
  double v_max = 1.0;  // eq. (8) gain: handle offset [m] -> velocity [m/s] [1/s]
  double w_max = 1.0;  // eq. (9) gain: handle skew part [-] -> angular rate [rad/s] [1/s]
  Vec3 v_ref_limit_Sref = Vec3::Constant(1.0);      // |v_ref| per axis of Sref [m/s]
  Vec3 w_ref_limit_Sref = Vec3::Constant(1.0);      // |w_ref| per axis of Sref [rad/s]
  // Max rate of change of the reference twist, so a sudden grab of the handle does not
  // step the vehicle's reference velocity. A non-positive entry disables that axis' limit.
  Vec3 a_ref_limit_Sref = Vec3::Constant(2.0);      // [m/s^2] per axis
  Vec3 alpha_ref_limit_Sref = Vec3::Constant(4.0);  // [rad/s^2] per axis
};

// The reference the station sends: pose of Sref in W and the body twist it moves with.
struct ReferenceState {
  SE3 X_WSref;                   // pose of Sref in W [m]
  Vec3 v_ref_Sref = Vec3::Zero();   // linear velocity in Sref [m/s]
  Vec3 w_ref_Sref = Vec3::Zero();   // angular rate in Sref [rad/s]
};

// Eq. (8)-(9), before limits: [v_max p_H; w_max/2 (R_H - R_H^T)^vee], a twist in Sref
// [m/s; rad/s] (the operator's frame M is taken aligned with S, as in the paper).
//   X_MH: handle pose in its idle frame M [m].
inline Twist rate_control_command(const RateControlParams& params, const SE3& X_MH) {
  Twist xi;
  xi.head<3>() = params.v_max * X_MH.p;
  xi.tail<3>() = params.w_max * math::vee(X_MH.R);  // vee() takes the skew part: 1/2 (R - R^T)
  return xi;
}

namespace detail {
inline double clamp_abs(double x, double limit) {
  if (!(limit > 0.0)) return x;
  return x > limit ? limit : (x < -limit ? -limit : x);
}
// Moves `current` toward `target`, per axis at most `rate_limit * dt`, then clamps |.|.
inline Vec3 slew_and_clamp(const Vec3& current, const Vec3& target, const Vec3& rate_limit,
                           const Vec3& abs_limit, double dt) {
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    const double wanted = clamp_abs(target[i], abs_limit[i]);
    const double step = rate_limit[i] > 0.0 ? clamp_abs(wanted - current[i], rate_limit[i] * dt)
                                            : wanted - current[i];
    out[i] = clamp_abs(current[i] + step, abs_limit[i]);
  }
  return out;
}
}  // namespace detail

// One step of the reference: limit the commanded twist (magnitude, then slew), then move
// Sref with the limited twist over dt [s]: X_WSref <- X_WSref exp([v; w] dt).
//   command_Sref: twist command in Sref [m/s; rad/s], usually rate_control_command().
inline ReferenceState step_reference(const RateControlParams& params, const ReferenceState& prev,
                                     const Twist& command_Sref, double dt) {
  ReferenceState next;
  next.v_ref_Sref = detail::slew_and_clamp(prev.v_ref_Sref, command_Sref.head<3>(), params.a_ref_limit_Sref,
                                        params.v_ref_limit_Sref, dt);
  next.w_ref_Sref = detail::slew_and_clamp(prev.w_ref_Sref, command_Sref.tail<3>(),
                                        params.alpha_ref_limit_Sref, params.w_ref_limit_Sref, dt);
  Twist xi;
  xi << next.v_ref_Sref, next.w_ref_Sref;
  next.X_WSref = math::integrate_body(prev.X_WSref, xi, dt);
  return next;
}

}  // namespace teleop::control
