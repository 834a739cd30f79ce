#include "sim/operator.hpp"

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
  p.D_H << 8.0, 8.0, 8.0, 0.2, 0.2, 0.2;
  p.kp << 300.0, 300.0, 300.0, 8.0, 8.0, 8.0;
  p.kd << 30.0, 30.0, 30.0, 1.5, 1.5, 1.5;
  return p;
}

}  // namespace

OperatorParams paper_like_operator() {
  OperatorParams p = base_operator();
  Mat6& C = p.coupling;  // C(i, j): effort on axis i per unit of intended effort on axis j
  // Translation inputs: strong y <-> z coupling, a little x <-> y and x -> z.
  C(1, 2) = 0.30;
  C(2, 1) = 0.25;
  C(0, 1) = 0.05;
  C(1, 0) = 0.05;
  C(2, 0) = 0.10;
  // Rotation inputs: the wrist drags the handle in x and y (N per N m); ~1-2 cm at the
  // paper's recentering stiffness for a 0.35 rad input.
  C(0, 3) = 0.6;
  C(1, 3) = 0.8;
  C(0, 4) = 0.8;
  C(1, 4) = 0.6;
  C(0, 5) = 0.7;
  C(1, 5) = 0.7;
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
  t_noise_ = 0.0;
}

bool SimulatedOperator::grasping(double t) const {
  const Intent* in = active_intent(scenario_, t);
  return in == nullptr || in->kind != IntentKind::kRelease;
}

void SimulatedOperator::advance_noise(double t) {
  Vec6 sigma;
  sigma << Vec3::Constant(params_.noise_force_N), Vec3::Constant(params_.noise_torque_Nm);
  if (!noise_started_) {
    for (int i = 0; i < 6; ++i) noise_H_[i] = sigma[i] * normal_(rng_);
    noise_started_ = true;
    t_noise_ = t;
    return;
  }
  const double dt = t - t_noise_;
  if (dt <= 0.0) return;
  // Exact discretisation of a first-order Gauss-Markov process: the stationary std dev
  // does not depend on the caller's step.
  const double a = std::exp(-dt / params_.noise_corr_time_s);
  const double b = std::sqrt(1.0 - a * a);
  for (int i = 0; i < 6; ++i) noise_H_[i] = a * noise_H_[i] + b * sigma[i] * normal_(rng_);
  t_noise_ = t;
}

Wrench SimulatedOperator::active_wrench_H(double t, const HandleState& s) {
  advance_noise(t);
  const Intent* in = active_intent(scenario_, t);
  if (in != nullptr && in->kind == IntentKind::kRelease) return Wrench::Zero();

  const math::Mat3& R_MH = s.X_MH.R;
  Wrench intended_M = Wrench::Zero();
  if (in != nullptr) {
    const double t_local = trial_time(scenario_, t).t_local;
    const double env = intent_envelope(*in, t_local);

    auto pd_toward = [&](const Vec6& target_M, const Vec6& mask) {
      Vec6 e_M;
      e_M.head<3>() = target_M.head<3>() - s.X_MH.p;
      // Geodesic error from the handle to the target attitude, in H, then seen from M.
      const math::Mat3 R_target = math::exp_so3<double>(Vec3(target_M.tail<3>()));
      e_M.tail<3>() = R_MH * math::log_so3<double>(math::Mat3(R_MH.transpose() * R_target));
      Twist V_M;
      V_M << R_MH * s.V_H.head<3>(), R_MH * s.V_H.tail<3>();
      return Wrench(mask.cwiseProduct(params_.kp.cwiseProduct(e_M) - params_.kd.cwiseProduct(V_M)));
    };
    auto nonzero = [](const Vec6& v) {
      return Vec6((v.array() != 0.0).cast<double>().matrix());
    };

    switch (in->kind) {
      case IntentKind::kHoldDisplacement:
        intended_M = pd_toward(env * in->target(), nonzero(in->direction));
        break;
      case IntentKind::kPush:
        intended_M = env * in->target();
        break;
      case IntentKind::kMultisine:
        if (in->signal == MultisineSignal::kForce) {
          intended_M = multisine_value(*in, t_local);
        } else {
          intended_M = pd_toward(multisine_value(*in, t_local), nonzero(in->amplitudes));
        }
        break;
      case IntentKind::kRelease:
        break;
    }
  }
  const Wrench effective_M = intended_M + params_.coupling * intended_M;
  Wrench out_H;
  out_H << R_MH.transpose() * effective_M.head<3>(), R_MH.transpose() * effective_M.tail<3>();
  return out_H + noise_H_;
}

}  // namespace teleop::sim
