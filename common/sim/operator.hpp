#pragma once
// Simulated human operator: turns a scenario's intents into the active wrench tau_H,act of
// eq. (1) that the hand applies to the haptic handle. It reproduces what the paper observed
// with a real operator: intended effort leaks into other axes (y<->z during translations,
// x/y translation during rotations) and the hand is never perfectly still.
//
// Model of the hand, all in the handle idle frame M unless said otherwise:
//   * hold_displacement: a PD on the intended axes toward value * direction * envelope.
//   * every axis the intent does not drive (all of them between intents): a loose PD toward
//     idle plus a slow integral -- the operator keeps the handle still and corrects drift,
//     which under rate control would otherwise turn a felt torque into a runaway rotation.
//   * push: a feed-forward wrench value * direction * envelope.
//   * release: hand off (zero wrench, see grasping()); the device recenters alone.
//   * multisine: feed-forward (force) or PD-tracked (displacement) excitation.
//   * no intent (gaps, rests): hand on the handle, passive, zero active wrench.
// effective = (I + coupling) * intended + idle hold, rotated into H, plus band-limited Gaussian
// noise (first-order Gauss-Markov, stationary std dev noise_*). Deterministic for a seed.

#include <cstdint>
#include <random>

#include "math/lie.hpp"
#include "sim/scenario.hpp"

namespace teleop::sim {

using math::Mat6;
using math::Twist;

struct OperatorParams {
  Vec6 M_H = Vec6::Ones();   // human arm inertia diagonal [kg; kg m^2]
  Vec6 D_H = Vec6::Zero();   // human arm damping diagonal [N s/m; N m s]
  Mat6 coupling = Mat6::Zero();  // leak: effective = (I + coupling) intended; 0 = perfect
  double noise_force_N = 0.0;    // stationary std dev per axis [N]
  double noise_torque_Nm = 0.0;  // stationary std dev per axis [N m]
  double noise_corr_time_s = 0.05;  // correlation time of the noise [s]
  Vec6 kp = Vec6::Zero();  // human PD stiffness toward the intended displacement [N/m; N m/rad]
  Vec6 kd = Vec6::Zero();  // human PD damping [N s/m; N m s]
  // On the axes not driven by the intent: PD toward idle [N/m; N m/rad], [N s/m; N m s] and
  // integral gain [N/(m s); N m/(rad s)], the integral wrench bounded by idle_integral_max.
  Vec6 kp_idle = Vec6::Zero();
  Vec6 kd_idle = Vec6::Zero();
  Vec6 ki_idle = Vec6::Zero();
  Vec6 idle_integral_max = (Vec6() << 20.0, 20.0, 20.0, 2.0, 2.0, 2.0).finished();  // [N; N m]
  std::uint64_t seed = 1;
};

// An operator with the cross-axis coupling of the paper's Fig. 4 and hand tremor. Units of
// the coupling entries: [N/N] within a block, [N/(N m)] for rotation->translation leaks.
OperatorParams paper_like_operator();
// Same arm impedance and PD, no coupling, no noise.
OperatorParams perfect_operator();

// What the haptic device knows about its handle.
struct HandleState {
  math::SE3 X_MH;             // handle pose in the idle frame M [m]
  Twist V_H = Twist::Zero();  // [v; w] of H relative to M, in H [m/s; rad/s]
  // Human's interaction wrench on the handle, in H [N; N m]: what a handle F/T sensor reads.
  Wrench tau_H = Wrench::Zero();
};

class SimulatedOperator {
 public:
  SimulatedOperator(OperatorParams params, Scenario scenario);

  // tau_H,act of eq. (1) at global scenario time t [s], in H [N; N m]. Times must not go
  // backwards; calling twice with the same t returns the same noise sample.
  Wrench active_wrench_H(double t, const HandleState& s);
  // False while a release intent is active (hand off the handle).
  bool grasping(double t) const;
  // Restarts the noise process from the seed.
  void reset();

  const Scenario& scenario() const { return scenario_; }
  const OperatorParams& params() const { return params_; }

 private:
  void advance_noise(double t, double dt);
  Wrench driven_effort_M(const Intent& in, double t, const HandleState& s, const Twist& V_M,
                         Vec6& driven) const;

  OperatorParams params_;
  Scenario scenario_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec6 noise_H_ = Vec6::Zero();
  bool noise_started_ = false;
  double t_last_ = 0.0;
  bool started_ = false;
  Vec6 idle_integral_M_ = Vec6::Zero();  // integral of the idle-axis error, in M [m s; rad s]
  const Intent* last_intent_ = nullptr;
};

}  // namespace teleop::sim
