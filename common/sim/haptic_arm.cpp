#include "sim/haptic_arm.hpp"

#include <stdexcept>

namespace teleop::sim {

HapticArm::HapticArm(AdmittanceParams adm, OperatorParams human) : adm_(adm), human_(human) {
  if ((adm_.M_adm.array() <= 0).any() || (adm_.D_adm.array() < 0).any()) {
    throw std::invalid_argument("AdmittanceParams: M_adm must be > 0 and D_adm >= 0");
  }
  if ((human_.M_H.array() < 0).any() || (human_.D_H.array() < 0).any()) {
    throw std::invalid_argument("OperatorParams: M_H and D_H must be >= 0");
  }
}

void HapticArm::reset() { state_ = HandleState{}; }

void HapticArm::reset(const HandleState& s) { state_ = s; }

const HandleState& HapticArm::step(double dt, const Wrench& tau_H_act, const Wrench& tau_fb_M) {
  const math::Mat3 Rt = state_.X_MH.R.transpose();
  Wrench tau_fb_H;
  tau_fb_H << Rt * tau_fb_M.head<3>(), Rt * tau_fb_M.tail<3>();

  const Vec6 M = grasped_ ? Vec6(adm_.M_adm + human_.M_H) : adm_.M_adm;
  const Vec6 D = grasped_ ? Vec6(adm_.D_adm + human_.D_H) : adm_.D_adm;
  const Wrench act = grasped_ ? tau_H_act : Wrench::Zero();

  // Implicit in the damping: stable for any dt whatever D/M the identification picks.
  const Twist V_old = state_.V_H;
  const Twist V_new = (M.cwiseProduct(V_old) + dt * (act + tau_fb_H)).cwiseQuotient(M + dt * D);
  const Vec6 dV = (V_new - V_old) / dt;
  state_.tau_H = grasped_ ? Wrench(act - human_.M_H.cwiseProduct(dV) -
                                   human_.D_H.cwiseProduct(V_new))
                          : Wrench::Zero();
  state_.V_H = V_new;
  state_.X_MH = math::integrate_body<double>(state_.X_MH, V_new, dt);
  state_.X_MH.R = math::orthonormalize<double>(state_.X_MH.R);
  return state_;
}

double HapticArm::kinetic_energy_J() const {
  const Vec6 M = grasped_ ? Vec6(adm_.M_adm + human_.M_H) : adm_.M_adm;
  return 0.5 * state_.V_H.dot(M.cwiseProduct(state_.V_H));
}

}  // namespace teleop::sim
