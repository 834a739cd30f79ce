#include "sim/operator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace teleop::sim {

namespace {

// Human arm at the handle: a few kg at the hand, wrist inertia of a few g m^2, damping and
// stiffness in the range reported for relaxed-to-moderate grasps. The PD is stiff enough to
// reach ~85 % of an intended displacement against the paper's recentering spring (50 N/m,
// 2 N m/rad) and damped to ~0.35-0.45 of critical with the device admittance.
OperatorParams base_operator() {
  OperatorParams p;
  p.M_H << 1.5, 1.5, 1.5, 0.01, 0.01, 0.01;
  p.D_H << 20.0, 20.0, 20.0, 0.5, 0.5, 0.5;
  p.kp << 300.0, 300.0, 300.0, 8.0, 8.0, 8.0;
  p.kd << 30.0, 30.0, 30.0, 1.5, 1.5, 1.5;
  // Loose in translation (so leaks show, as in the paper), firmer at the wrist; the integral
  // corrects drift within ~3 s (translation) and ~0.6 s (rotation).
  p.kp_idle << 60.0, 60.0, 60.0, 10.0, 10.0, 10.0;
  p.kd_idle << 10.0, 10.0, 10.0, 1.5, 1.5, 1.5;
  p.ki_idle << 40.0, 40.0, 40.0, 20.0, 20.0, 20.0;
  return p;
}

// Error from the handle to a target pose [m; rad], in M; rotation along the geodesic.
Vec6 error_to(const HandleState& s, const Vec6& target_M) {
  const math::Mat3& R_MH = s.X_MH.R;
  Vec6 e_M;
  e_M.head<3>() = target_M.head<3>() - s.X_MH.p;
  const math::Mat3 R_target = math::exp_so3<double>(Vec3(target_M.tail<3>()));
  e_M.tail<3>() = R_MH * math::log_so3<double>(math::Mat3(R_MH.transpose() * R_target));
  return e_M;
}

Vec6 nonzero(const Vec6& v) { return Vec6((v.array() != 0.0).cast<double>().matrix()); }

}  // namespace

OperatorParams paper_like_operator() {
  OperatorParams p = base_operator();
  Mat6& C = p.coupling;  // C(i, j): effort on axis i per unit of intended effort on axis j
  // Translation inputs: strong y <-> z coupling, a little x <-> y and x -> z.
  // With the loose idle hold (60 N/m + 50 N/m recentering) y moves ~0.3 x z.
  C(1, 2) = 0.70;
  C(2, 1) = 0.60;
  C(0, 1) = 0.10;
  C(1, 0) = 0.10;
  C(2, 0) = 0.20;
  // Rotation inputs: the wrist drags the handle in x and y (N per N m); ~0.5-1 cm for a
  // 0.35 rad input against the paper's recentering.
  C(0, 3) = 1.2;
  C(1, 3) = 1.6;
  C(0, 4) = 1.6;
  C(1, 4) = 1.2;
  C(0, 5) = 1.4;
  C(1, 5) = 1.4;
  // ... and couples roll and pitch weakly.
  C(3, 4) = 0.10;
  C(4, 3) = 0.10;
  p.noise_force_N = 0.3;
  p.noise_torque_Nm = 0.02;
  p.seed = 1;
  return p;
}

OperatorParams perfect_operator() { return base_operator(); }

SimulatedOperator::SimulatedOperator(OperatorParams params, Scenario scenario)
    : params_(std::move(params)), scenario_(std::move(scenario)), rng_(params_.seed) {
  if (!(params_.noise_force_N >= 0) || !(params_.noise_torque_Nm >= 0) ||
      !(params_.noise_corr_time_s > 0)) {
    throw std::invalid_argument(
        "OperatorParams: noise std devs must be >= 0 and noise_corr_time_s > 0");
  }
}

void SimulatedOperator::reset() {
  rng_.seed(params_.seed);
  normal_.reset();
  noise_H_.setZero();
  noise_started_ = false;
  started_ = false;
  t_last_ = 0.0;
  idle_integral_M_.setZero();
  last_intent_ = nullptr;
}

bool SimulatedOperator::grasping(double t) const {
  const Intent* in = active_intent(scenario_, t);
  return in == nullptr || in->kind != IntentKind::kRelease;
}

void SimulatedOperator::advance_noise(double /*t*/, double dt) {
  Vec6 sigma;
  sigma << Vec3::Constant(params_.noise_force_N), Vec3::Constant(params_.noise_torque_Nm);
  if (!noise_started_) {
    for (int i = 0; i < 6; ++i) noise_H_[i] = sigma[i] * normal_(rng_);
    noise_started_ = true;
    return;
  }
  if (dt <= 0.0) return;
  // Exact discretisation of a first-order Gauss-Markov process: the stationary std dev
  // does not depend on the caller's step.
  const double a = std::exp(-dt / params_.noise_corr_time_s);
  const double b = std::sqrt(1.0 - a * a);
  for (int i = 0; i < 6; ++i) noise_H_[i] = a * noise_H_[i] + b * sigma[i] * normal_(rng_);
}

// The effort of the intent on the axes it drives (set to 1 in `driven`), in M.
Wrench SimulatedOperator::driven_effort_M(const Intent& in, double t, const HandleState& s,
                                          const Twist& V_M, Vec6& driven) const {
  Wrench driven_M = Wrench::Zero();
  const double t_local = trial_time(scenario_, t).t_local;
  const double env = intent_envelope(in, t_local);
  switch (in.kind) {
    case IntentKind::kHoldDisplacement:
      driven = nonzero(in.direction);
      driven_M = params_.kp.cwiseProduct(error_to(s, env * in.target())) -
                 params_.kd.cwiseProduct(V_M);
      break;
    case IntentKind::kPush:
      driven = nonzero(in.direction);
      driven_M = env * in.target();
      break;
    case IntentKind::kMultisine:
      driven = nonzero(in.amplitudes);
      if (in.signal == MultisineSignal::kForce) {
        driven_M = multisine_value(in, t_local);
      } else {
        driven_M = params_.kp.cwiseProduct(error_to(s, multisine_value(in, t_local))) -
                   params_.kd.cwiseProduct(V_M);
      }
      break;
    case IntentKind::kRelease:
      break;
  }
  return driven_M;
}

Wrench SimulatedOperator::active_wrench_H(double t, const HandleState& s) {
  const double dt = started_ ? std::max(0.0, t - t_last_) : 0.0;
  started_ = true;
  t_last_ = std::max(t_last_, t);
  advance_noise(t, dt);

  const Intent* in = active_intent(scenario_, t);
  if (in != last_intent_) {
    // A new task: the operator re-grips, whatever drift correction was held is let go.
    idle_integral_M_.setZero();
    last_intent_ = in;
  }
  if (in != nullptr && in->kind == IntentKind::kRelease) return Wrench::Zero();

  const math::Mat3& R_MH = s.X_MH.R;
  Twist V_M;
  V_M << R_MH * s.V_H.head<3>(), R_MH * s.V_H.tail<3>();
  Wrench driven_M = Wrench::Zero();  // effort on the axes the intent drives
  Vec6 driven = Vec6::Zero();        // 1 on those axes
  if (in != nullptr) driven_M = driven_effort_M(*in, t, s, V_M, driven);
  const Vec6 idle = Vec6::Ones() - driven;
  const Vec6 e_idle_M = idle.cwiseProduct(error_to(s, Vec6::Zero()));
  idle_integral_M_ += dt * e_idle_M;
  const Wrench integral_M = params_.ki_idle.cwiseProduct(idle_integral_M_)
                                .cwiseMax(-params_.idle_integral_max)
                                .cwiseMin(params_.idle_integral_max);
  // Anti-windup: keep the state consistent with the clamped output.
  for (int i = 0; i < 6; ++i) {
    if (params_.ki_idle[i] > 0) idle_integral_M_[i] = integral_M[i] / params_.ki_idle[i];
  }
  const Wrench intended_M = driven.cwiseProduct(driven_M);
  const Wrench holding_M = idle.cwiseProduct(params_.kp_idle.cwiseProduct(e_idle_M) -
                                             params_.kd_idle.cwiseProduct(V_M) + integral_M);
  // Only the deliberate effort leaks; the idle hold is what fights the leak.
  const Wrench effective_M = intended_M + params_.coupling * intended_M + holding_M;
  Wrench out_H;
  out_H << R_MH.transpose() * effective_M.head<3>(), R_MH.transpose() * effective_M.tail<3>();
  return out_H + noise_H_;
}

}  // namespace teleop::sim
