#pragma once
// Simulated omnidirectional aerial vehicle (OMAV): the plant the vehicle core controls.
// Two fidelities behind one interface:
//   * kIdealImpedance integrates the closed-loop eq. (3) directly, i.e. it assumes the
//     impedance controller of the vehicle renders M_v, D_v, K_v perfectly. Useful for the
//     stability sweeps of the teleoperation loop.
//   * kRigidBody integrates the 6-DoF rigid body driven by the control wrench the vehicle
//     core computes, with actuator saturation, so large contact forces degrade tracking.
// Gravity is assumed compensated by the flight controller in both models.

#include "control/models.hpp"
#include "math/lie.hpp"

namespace teleop::sim {

using math::Mat3;
using math::Vec3;
using math::Vec6;
using math::Wrench;

// Defaults in the spirit of the OMAV of the paper's ref. [Bodie 2020]: ~4.5 kg with the
// contact rod, arm-span ~1 m. Rendered inertia = physical inertia (no inertia shaping, no
// force feedback in the controller). K_v is soft in translation (60 N/m: ~0.6 Hz) so contact
// forces stay moderate when the rate-controlled reference runs into a wall, and stiffer in
// rotation (30 N m/rad: ~2.7 Hz attitude bandwidth) so that friction at the 0.6 m rod
// pitches the vehicle by a few degrees only, as in the paper's Fig. 6. D_v is critically
// damped: D = 2 sqrt(K M).
struct OmavParams {
  enum Model { kIdealImpedance, kRigidBody };

  // Rendered impedance diagonals, [linear; angular].
  Vec6 M_v = (Vec6() << 4.5, 4.5, 4.5, 0.10, 0.10, 0.16).finished();  // [kg; kg m^2]
  Vec6 D_v = (Vec6() << 33.0, 33.0, 33.0, 3.5, 3.5, 4.4).finished();   // [N s/m; N m s]
  Vec6 K_v = (Vec6() << 60.0, 60.0, 60.0, 30.0, 30.0, 30.0).finished();  // [N/m; N m/rad]
  double mass_kg = 4.5;
  Vec3 inertia_diag_kgm2 = Vec3(0.10, 0.10, 0.16);  // principal inertia in S [kg m^2]
  // Per-axis bound on the control wrench beyond gravity compensation, in S [N; N m]: about
  // 0.7 g of spare thrust and what 12 rotors on 0.35 m arms can give in torque.
  Vec6 wrench_max = (Vec6() << 30.0, 30.0, 30.0, 5.0, 5.0, 5.0).finished();
  Model model = kIdealImpedance;
};

struct OmavState {
  math::SE3 X_WS;              // pose of the body frame S (origin at the CoM) in W [m]
  Vec3 v_W = Vec3::Zero();     // CoM velocity in W [m/s]
  Vec3 w_S = Vec3::Zero();     // angular velocity of S relative to W, in S [rad/s]
};

class Omav {
 public:
  Omav(OmavParams params, OmavState initial);

  const OmavState& state() const { return state_; }
  const OmavParams& params() const { return params_; }
  void reset(const OmavState& s);

  // Advances by dt [s] with semi-implicit Euler (velocity first, then pose on SE(3) with the
  // exponential map).
  //   u_S: control wrench at the CoM in S [N; N m], beyond gravity compensation; used by
  //        kRigidBody, clamped per axis to wrench_max.
  //   wrench_ext_S: true external wrench at the CoM in S [N; N m]; used by both models.
  //   e: tracking error of the current state to the current reference, eq. (4)-(7), in S;
  //      used by kIdealImpedance. The reference acceleration is not fed forward (a rate-
  //      control reference does not transmit it): eq. (3) gives the relative acceleration.
  void step(double dt, const Wrench& u_S, const Wrench& wrench_ext_S,
            const control::TrackingError& e);

  // The control wrench actually applied in the last kRigidBody step (after saturation).
  const Wrench& applied_u_S() const { return applied_u_S_; }
  bool saturated() const { return saturated_; }

 private:
  OmavParams params_;
  OmavState state_;
  Wrench applied_u_S_ = Wrench::Zero();
  bool saturated_ = false;
};

// Eq. (4)-(7) from an OmavState and a reference pose X_WSref [m], v_ref_W [m/s] in W and
// w_ref_Sref [rad/s] in Sref. Convenience for tests and simple runners.
control::TrackingError tracking_error(const OmavState& s, const math::SE3& X_WSref,
                                      const Vec3& v_ref_W, const Vec3& w_ref_Sref);

}  // namespace teleop::sim
