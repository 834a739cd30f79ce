#pragma once
// The paper's dynamic models as pure functions (eq. 1-7), templated on the scalar so the
// same expressions simulate (double) and identify (ceres::Jet). Diagonal matrices are
// passed as 6-vectors of their diagonals, ordered [linear; angular].

#include "math/lie.hpp"

namespace teleop::control {

using math::Mat3T;
using math::Vec3T;
using math::Vec6T;

// Eq. (4)-(7): tracking errors, all expressed in S.
//   R_WS, p_WS: vehicle attitude and CoM position in W [m]
//   v_W: CoM velocity in W [m/s]; w_S: angular rate in S [rad/s]
//   R_WSref, p_WSref, v_ref_W [m/s] in W, w_ref_Sref [rad/s] in Sref.
template <class S>
struct TrackingErrorT {
  Vec3T<S> e_p;  // [m]
  Vec3T<S> e_R;  // [rad] (small-angle)
  Vec3T<S> e_v;  // [m/s]
  Vec3T<S> e_w;  // [rad/s]
  Vec6T<S> pose() const { return (Vec6T<S>() << e_p, e_R).finished(); }
  Vec6T<S> twist() const { return (Vec6T<S>() << e_v, e_w).finished(); }
};
using TrackingError = TrackingErrorT<double>;

template <class S>
TrackingErrorT<S> tracking_error(const Mat3T<S>& R_WS, const Vec3T<S>& p_WS, const Vec3T<S>& v_W,
                                 const Vec3T<S>& w_S, const Mat3T<S>& R_WSref,
                                 const Vec3T<S>& p_WSref, const Vec3T<S>& v_ref_W,
                                 const Vec3T<S>& w_ref_Sref) {
  TrackingErrorT<S> e;
  const Mat3T<S> Rt = R_WS.transpose();
  e.e_p = Rt * (p_WS - p_WSref);
  e.e_R = math::attitude_error<S>(R_WS, R_WSref);
  e.e_v = Rt * (v_W - v_ref_W);
  e.e_w = w_S - Rt * R_WSref * w_ref_Sref;
  return e;
}

// Eq. (1): human arm, M_H dV + D_H V = -tau_H + tau_H_act. Returns dV (in H).
template <class S>
Vec6T<S> human_acceleration(const Vec6T<S>& M_H, const Vec6T<S>& D_H, const Vec6T<S>& V_H,
                            const Vec6T<S>& tau_H, const Vec6T<S>& tau_H_act) {
  return ((tau_H_act - tau_H) - D_H.cwiseProduct(V_H)).cwiseQuotient(M_H);
}

// Eq. (2): admittance-controlled haptic device, M_adm dV + D_adm V = tau_H + tau_fb.
//   V_H: handle twist [v; w] in H [m/s; rad/s]; tau_H: human wrench on the handle [N; N m];
//   tau_fb: feedback wrench to render [N; N m]. Returns dV (in H).
template <class S>
Vec6T<S> admittance_acceleration(const Vec6T<S>& M_adm, const Vec6T<S>& D_adm,
                                 const Vec6T<S>& V_H, const Vec6T<S>& tau_H,
                                 const Vec6T<S>& tau_fb) {
  return ((tau_H + tau_fb) - D_adm.cwiseProduct(V_H)).cwiseQuotient(M_adm);
}

// Eq. (3): rendered closed-loop impedance, M_v [a; alpha] + D_v e_twist + K_v e_pose = tau_ext.
//   tau_ext: external wrench at the CoM in S [N; N m]. Returns [a; alpha] in S, the
//   acceleration relative to the reference motion [m/s^2; rad/s^2].
template <class S>
Vec6T<S> impedance_acceleration(const Vec6T<S>& M_v, const Vec6T<S>& D_v, const Vec6T<S>& K_v,
                                const TrackingErrorT<S>& e, const Vec6T<S>& tau_ext) {
  return (tau_ext - D_v.cwiseProduct(e.twist()) - K_v.cwiseProduct(e.pose())).cwiseQuotient(M_v);
}

}  // namespace teleop::control
