#include "vehicle/pose_estimator.hpp"

#include <algorithm>

namespace teleop::vehicle {

void PoseEstimator::reset(const EstimatedState& s) {
  s_ = s;
  head_ = 0;
  filled_ = 1;
  history_[0] = {s.X_WS.p, s.X_WS.R};
}

void PoseEstimator::propagate(double dt, const math::Vec3& gyro_S, const math::Vec3& f_S) {
  // Semi-implicit: velocity first, then position; the attitude on SO(3).
  const math::Vec3 a_W = s_.X_WS.R * f_S + p_.g_W;
  s_.v_W += dt * a_W;
  s_.X_WS.p += dt * s_.v_W;
  s_.X_WS.R = math::orthonormalize<double>(math::integrate_body<double>(s_.X_WS.R, gyro_S, dt));
  s_.w_S = gyro_S;
  head_ = (head_ + 1) % kHistory;
  history_[head_] = {s_.X_WS.p, s_.X_WS.R};
  filled_ = std::min(filled_ + 1, kHistory);
}

void PoseEstimator::correct(const math::SE3& X_WS_measured, int age_steps) {
  const int age = std::clamp(age_steps, 0, filled_ - 1);
  const Past& then = history_[(head_ - age + kHistory) % kHistory];
  const math::Vec3 e_p = X_WS_measured.p - then.p;
  const math::Vec3 e_R = math::log_so3<double>(then.R.transpose() * X_WS_measured.R);
  apply(p_.gain_position * e_p, p_.gain_velocity * e_p, p_.gain_attitude * e_R);
}

void PoseEstimator::apply(const math::Vec3& dp, const math::Vec3& dv, const math::Vec3& dtheta_S) {
  s_.X_WS.p += dp;
  s_.v_W += dv;
  const math::Mat3 dR = math::exp_so3<double>(dtheta_S);
  s_.X_WS.R = s_.X_WS.R * dR;
  // The stored past shifts with the present, so the next innovation sees this correction.
  for (int i = 0; i < filled_; ++i) {
    Past& h = history_[(head_ - i + kHistory) % kHistory];
    h.p += dp;
    h.R = h.R * dR;
  }
}

}  // namespace teleop::vehicle
