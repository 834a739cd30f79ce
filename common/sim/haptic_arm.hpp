#pragma once
// Simulated admittance-controlled 6-DoF haptic device with the operator's hand on it: the
// operator arm eq. (1) rigidly coupled to the device eq. (2),
//   (M_H + M_adm) dV + (D_H + D_adm) V = tau_H,act + tau_fb,   tau_H from eq. (1),
// integrated with implicit damping (semi-implicit Euler) and the pose on SE(3) with the
// exponential map. With the hand off (set_grasped(false)) only M_adm, D_adm remain and
// tau_H = 0. The handle workspace is not limited.

#include "math/lie.hpp"
#include "sim/operator.hpp"

namespace teleop::sim {

// Paper Table I.
struct AdmittanceParams {
  Vec6 M_adm = (Vec6() << 10, 10, 10, 1, 1, 1).finished();  // [kg; kg m^2]
  Vec6 D_adm = (Vec6() << 5, 5, 5, 1, 1, 1).finished();     // [N s/m; N m s]
};

class HapticArm {
 public:
  HapticArm(AdmittanceParams adm, OperatorParams human);

  void reset();  // idle pose, at rest
  void reset(const HandleState& s);
  void set_grasped(bool grasped) { grasped_ = grasped; }
  bool grasped() const { return grasped_; }
  const HandleState& state() const { return state_; }

  // Advances by dt [s].
  //   tau_H_act: the human's active wrench, in H [N; N m] (ignored when not grasped).
  //   tau_fb_M: feedback wrench the device renders, in M [N; N m]; M is aligned with S (the
  //             paper's assumption), so the station's tau_fb is passed as is. It is rotated
  //             into H here, because the device pushes along its base axes.
  const HandleState& step(double dt, const Wrench& tau_H_act, const Wrench& tau_fb_M);

  // 1/2 V^T M V of the moving mass (device, plus the arm when grasped) [J].
  double kinetic_energy_J() const;

 private:
  AdmittanceParams adm_;
  OperatorParams human_;
  HandleState state_;
  bool grasped_ = true;
};

}  // namespace teleop::sim
