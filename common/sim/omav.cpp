#include "sim/omav.hpp"

#include <algorithm>
#include <stdexcept>

namespace teleop::sim {

Omav::Omav(OmavParams params, OmavState initial) : params_(params), state_(initial) {
  if ((params_.M_v.array() <= 0).any() || params_.mass_kg <= 0 ||
      (params_.inertia_diag_kgm2.array() <= 0).any()) {
    throw std::invalid_argument("OmavParams: M_v, mass_kg and inertia_diag_kgm2 must be > 0");
  }
  if ((params_.wrench_max.array() < 0).any()) {
    throw std::invalid_argument("OmavParams: wrench_max must be >= 0");
  }
}

void Omav::reset(const OmavState& s) {
  state_ = s;
  applied_u_S_.setZero();
  saturated_ = false;
}

void Omav::step(double dt, const Wrench& u_S, const Wrench& wrench_ext_S,
                const control::TrackingError& e) {
  const Mat3& R = state_.X_WS.R;
  if (params_.model == OmavParams::kIdealImpedance) {
    const Vec6 acc_rel_S =
        control::impedance_acceleration<double>(params_.M_v, params_.D_v, params_.K_v, e,
                                                wrench_ext_S);
    // v = v_ref + R e_v: advancing e_v by the relative acceleration advances v by R a_rel.
    state_.v_W += dt * (R * acc_rel_S.head<3>());
    state_.w_S += dt * acc_rel_S.tail<3>();
    applied_u_S_.setZero();
    saturated_ = false;
  } else {
    const Wrench u = u_S.cwiseMax(-params_.wrench_max).cwiseMin(params_.wrench_max);
    saturated_ = (u.array() != u_S.array()).any();
    applied_u_S_ = u;
    const Vec3 f_S = u.head<3>() + wrench_ext_S.head<3>();
    const Vec3 tau_S = u.tail<3>() + wrench_ext_S.tail<3>();
    const Vec3& J = params_.inertia_diag_kgm2;
    const Vec3& w = state_.w_S;
    state_.v_W += dt * (R * f_S) / params_.mass_kg;
    state_.w_S += dt * (tau_S - w.cross(J.cwiseProduct(w))).cwiseQuotient(J);
  }
  state_.X_WS.p += dt * state_.v_W;
  state_.X_WS.R = math::integrate_body<double>(state_.X_WS.R, state_.w_S, dt);
  // Bounded drift over hours of 1 kHz steps.
  state_.X_WS.R = math::orthonormalize<double>(state_.X_WS.R);
}

control::TrackingError tracking_error(const OmavState& s, const math::SE3& X_WSref,
                                      const Vec3& v_ref_W, const Vec3& w_ref_Sref) {
  return control::tracking_error<double>(s.X_WS.R, s.X_WS.p, s.v_W, s.w_S, X_WSref.R,
                                         X_WSref.p, v_ref_W, w_ref_Sref);
}

}  // namespace teleop::sim
