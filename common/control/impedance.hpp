#pragma once
// The vehicle's impedance CONTROL LAW: the body wrench u_S that makes a rigid body of mass m
// and inertia J behave like the paper's closed loop eq. (3),
//   M_v [a; alpha] + D_v [e_v; e_w] + K_v [e_p; e_R] = tau_ext,
// in the spirit of [Bodie 2020]. The measured external wrench is fed forward (cancelled
// and re-injected through M_v), so the rendered inertia is M_v rather than the plant's.
// Templated on the scalar so identification can run the same law inside Ceres.
//
// Plant assumed (all at the CoM):
//   m dv_W = R_WS u_f_S + m g_W + f_ext_W          (v_W in W [m/s])
//   J dw_S + w_S x J w_S = u_tau_S + n_ext_S       (w_S in S [rad/s])
// where f_ext_W = R_WS f_ext_S and [f_ext_S; n_ext_S] = wrench_ext_S, the external wrench at
// the CoM in S [N; N m].
// The reference is taken as moving with constant twist between samples (rate control sends
// no acceleration), so [a; alpha] = [R^T dv_W; dw_S] is the commanded acceleration.

#include "control/models.hpp"

namespace teleop::control {

template <class S>
struct ImpedanceParamsT {
  // Eq. (3) gains, diagonals [x y z linear; x y z angular] in S. Chosen for a 4.5 kg
  // vehicle: rendered inertia 4.5 kg / 0.3 kg m^2; soft translational stiffness so contact
  // forces stay in the 5-20 N range of the paper for a few decimetres of reference
  // penetration; rotational stiffness high enough that a few N of friction at the 0.6 m rod
  // pitch the vehicle by a few degrees only (4 N x 0.6 m / 15 N m/rad = 9 deg); damping
  // ratio 1, D = 2 sqrt(K M): 2 sqrt(40 * 4.5) = 26.833, 2 sqrt(15 * 0.3) = 4.2426.
  Vec6T<S> M_v = (Vec6T<S>() << S(4.5), S(4.5), S(4.5), S(0.3), S(0.3), S(0.3)).finished();
  Vec6T<S> D_v =
      (Vec6T<S>() << S(26.833), S(26.833), S(26.833), S(4.2426), S(4.2426), S(4.2426)).finished();
  Vec6T<S> K_v = (Vec6T<S>() << S(40), S(40), S(40), S(15), S(15), S(15)).finished();
  // Plant model used for the compensation terms.
  S mass = S(4.5);                                                   // [kg]
  Mat3T<S> J = (Vec3T<S>(S(0.3), S(0.3), S(0.3))).asDiagonal();      // [kg m^2] in S
  Vec3T<S> g_W = Vec3T<S>(S(0), S(0), S(-9.81));                     // gravity in W [m/s^2]
  // Actuator saturation of u_S, per axis of S; non-positive disables.
  Vec3T<S> force_limit_S = Vec3T<S>::Constant(S(80));   // [N]
  Vec3T<S> torque_limit_S = Vec3T<S>::Constant(S(8));   // [N m]
  bool external_wrench_feedforward = true;  // false: plain PD + gravity, the plant's inertia shows
};
using ImpedanceParams = ImpedanceParamsT<double>;

template <class S>
struct ImpedanceOutputT {
  Vec6T<S> u_S = Vec6T<S>::Zero();  // body wrench to apply at the CoM, in S [N; N m]
  Vec6T<S> acceleration_des_S = Vec6T<S>::Zero();  // [a; alpha] from eq. (3) [m/s^2; rad/s^2]
  bool saturated = false;  // some axis of u_S hit its limit
};
using ImpedanceOutput = ImpedanceOutputT<double>;

// u_S for the plant above.
//   e: eq. (4)-(7) errors (tracking_error()); R_WS: attitude; w_S: angular rate [rad/s];
//   tau_ext_meas_S: measured external wrench at the CoM in S [N; N m].
template <class S>
ImpedanceOutputT<S> impedance_control(const ImpedanceParamsT<S>& p, const TrackingErrorT<S>& e,
                                      const Mat3T<S>& R_WS, const Vec3T<S>& w_S,
                                      const Vec6T<S>& tau_ext_meas_S) {
  ImpedanceOutputT<S> out;
  const Vec6T<S> tau_ff = p.external_wrench_feedforward ? tau_ext_meas_S : Vec6T<S>::Zero();
  out.acceleration_des_S = impedance_acceleration<S>(p.M_v, p.D_v, p.K_v, e, tau_ff);
  const Vec3T<S> a_S = out.acceleration_des_S.template head<3>();
  const Vec3T<S> alpha_S = out.acceleration_des_S.template tail<3>();
  Vec3T<S> f = p.mass * a_S - p.mass * (R_WS.transpose() * p.g_W) -
               tau_ff.template head<3>();
  Vec3T<S> tau = p.J * alpha_S + w_S.cross(Vec3T<S>(p.J * w_S)) - tau_ff.template tail<3>();
  auto saturate = [&out](S& value, const S& limit) {
    if (!(limit > S(0))) return;
    if (value > limit) {
      value = limit;
      out.saturated = true;
    } else if (value < -limit) {
      value = -limit;
      out.saturated = true;
    }
  };
  for (int i = 0; i < 3; ++i) {
    saturate(f[i], p.force_limit_S[i]);
    saturate(tau[i], p.torque_limit_S[i]);
  }
  out.u_S << f, tau;
  return out;
}

}  // namespace teleop::control
