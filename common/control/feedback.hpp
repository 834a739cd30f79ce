#pragma once
// Paper eq. (10)-(12): the wrench the station renders on the haptic handle, in M (taken
// aligned with S, as in the paper): recentering spring toward the idle pose plus the
// interaction wrench measured on the vehicle, each axis clamped to what the device may push.

#include "math/lie.hpp"

namespace teleop::control {

using math::SE3;
using math::Vec3;
using math::Vec6;
using math::Wrench;

struct FeedbackParams {
  // Eq. (11) stiffness diag(K_rec,t, K_rec,r), paper Table I [N/m x3; N m/rad x3].
  Vec6 K_rec = (Vec6() << 50, 50, 50, 2, 2, 2).finished();
  // Per-axis limits of the rendered total wrench (device and operator safety).
  Vec3 force_limit_M = Vec3::Constant(30.0);  // [N]
  Vec3 torque_limit_M = Vec3::Constant(3.0);  // [N m]
  bool recentering_enabled = true;   // the paper's push-and-slide run rendered interaction only
  bool interaction_enabled = true;
};

// Eq. (11): tau_fb,rec = -K_rec [p_H; 1/2 (R_H - R_H^T)^vee], in M [N; N m].
//   X_MH: handle pose in M [m].
template <class S>
math::Vec6T<S> recentering_wrench(const math::Vec6T<S>& K_rec, const math::SE3T<S>& X_MH) {
  math::Vec6T<S> e;
  e << X_MH.p, math::vee(X_MH.R);
  return -K_rec.cwiseProduct(e);
}

// Eq. (12) transport: a wrench [f_c; tau_c] acting at the tool tip T, expressed in S, moved
// to the CoM: [f_c; tau_c + r_ST x f_c] [N; N m]. The Feedback message already carries the
// result (wrench_ext_S at the CoM, computed on the vehicle by the F/T pipeline), so the station
// renders that directly; this function is what produces it from a tool-tip measurement. The
// tool r_ST is the vehicle's (its world or model); the station learns it from VehicleState.
template <class S>
math::Vec6T<S> tool_wrench_to_com(const math::Vec3T<S>& f_T_S, const math::Vec3T<S>& tau_T_S,
                                  const math::Vec3T<S>& r_ST_S) {
  math::Vec6T<S> w;
  w << f_T_S, tau_T_S + r_ST_S.cross(f_T_S);
  return w;
}

// Eq. (12) as rendered: the external wrench at the CoM in S (= Feedback::wrench_ext_S), read
// in M. M is aligned with S, so this is the identity on the numbers; it exists so the frame
// change is one named place.
inline Wrench interaction_wrench_M(const Wrench& wrench_ext_com_S) { return wrench_ext_com_S; }

// Per-axis saturation of a wrench [N; N m]; non-positive limits disable that axis' clamp.
inline Wrench clamp_wrench(const Wrench& w, const Vec3& force_limit, const Vec3& torque_limit) {
  Wrench out = w;
  for (int i = 0; i < 6; ++i) {
    const double lim = i < 3 ? force_limit[i] : torque_limit[i - 3];
    if (lim > 0.0) out[i] = out[i] > lim ? lim : (out[i] < -lim ? -lim : out[i]);
  }
  return out;
}

struct FeedbackWrenches {
  Wrench recentering_M = Wrench::Zero();  // eq. (11) [N; N m]
  Wrench interaction_M = Wrench::Zero();  // eq. (12), after any watchdog gain [N; N m]
  Wrench total_M = Wrench::Zero();        // eq. (10), clamped [N; N m]
};

// Eq. (10): total = recentering + gain * interaction, then clamped per axis.
//   wrench_ext_com_S: external wrench at the CoM in S [N; N m];
//   interaction_gain in [0, 1] (the station's feedback watchdog ramp).
inline FeedbackWrenches feedback_wrench(const FeedbackParams& params, const SE3& X_MH,
                                        const Wrench& wrench_ext_com_S, double interaction_gain) {
  FeedbackWrenches out;
  if (params.recentering_enabled) out.recentering_M = recentering_wrench(params.K_rec, X_MH);
  if (params.interaction_enabled) {
    out.interaction_M = interaction_gain * interaction_wrench_M(wrench_ext_com_S);
  }
  out.total_M = clamp_wrench(Wrench(out.recentering_M + out.interaction_M), params.force_limit_M,
                             params.torque_limit_M);
  return out;
}

}  // namespace teleop::control
