#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/haptic_arm.hpp"
#include "sim/operator.hpp"

namespace teleop::sim {
namespace {

constexpr double kDt = 1e-3;

// Eq. (11) with the paper's K_rec, written here so the tests do not depend on the station.
Wrench recentering_M(const HandleState& s) {
  const math::Mat3& R = s.X_MH.R;
  Wrench w;
  w << -50.0 * s.X_MH.p, -2.0 * 0.5 * math::vee<double>(math::Mat3(R - R.transpose()));
  return w;
}

Scenario scenario_of(const std::string& yaml) { return parse_scenario(yaml, "test.yaml"); }

const char* kHoldZ = R"(
name: hold_z
duration_s: 8
intents:
  - {start_s: 0.5, end_s: 7, kind: hold_displacement, axis: 2, value: 0.05, ramp_s: 0.5}
)";

const char* kHoldRoll = R"(
name: hold_roll
duration_s: 8
intents:
  - {start_s: 0.5, end_s: 7, kind: hold_displacement, axis: 3, value: 0.35, ramp_s: 0.5}
)";

struct Trajectory {
  std::vector<HandleState> states;
  HandleState at(double t) const { return states.at(static_cast<std::size_t>(t / kDt)); }
};

// Operator and arm in closed loop with recentering feedback only (no vehicle).
Trajectory simulate(const OperatorParams& op_params, const Scenario& scenario, double t_end) {
  SimulatedOperator op(op_params, scenario);
  HapticArm arm(AdmittanceParams{}, op_params);
  Trajectory run;
  const int n = static_cast<int>(t_end / kDt);
  run.states.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    arm.set_grasped(op.grasping(t));
    const Wrench act = op.active_wrench_H(t, arm.state());
    run.states.push_back(arm.step(kDt, act, recentering_M(arm.state())));
  }
  return run;
}

bool identical(const Trajectory& a, const Trajectory& b) {
  if (a.states.size() != b.states.size()) return false;
  for (std::size_t i = 0; i < a.states.size(); ++i) {
    const HandleState& x = a.states[i];
    const HandleState& y = b.states[i];
    if (x.X_MH.p != y.X_MH.p || x.X_MH.R != y.X_MH.R || x.V_H != y.V_H || x.tau_H != y.tau_H) {
      return false;
    }
  }
  return true;
}

TEST(SimulatedOperator, SameSeedIsBitIdenticalOtherSeedDiffers) {
  const Scenario s = scenario_of(kHoldZ);
  OperatorParams p = paper_like_operator();
  p.seed = 42;
  const Trajectory a = simulate(p, s, 3.0);
  const Trajectory b = simulate(p, s, 3.0);
  EXPECT_TRUE(identical(a, b));
  p.seed = 43;
  const Trajectory c = simulate(p, s, 3.0);
  EXPECT_FALSE(identical(a, c));
  // Noise is small next to the intent: both runs still do the same thing.
  EXPECT_NEAR(a.at(2.9).X_MH.p.z(), c.at(2.9).X_MH.p.z(), 0.01);
}

TEST(SimulatedOperator, PerfectOperatorHoldsOnlyTheIntendedAxis) {
  const Trajectory run = simulate(perfect_operator(), scenario_of(kHoldZ), 6.0);
  const HandleState s = run.at(5.9);
  // PD (300 N/m) against recentering (50 N/m) reaches 300/350 of the target.
  EXPECT_NEAR(s.X_MH.p.z(), 0.05 * 300.0 / 350.0, 1e-3);
  EXPECT_LT(s.X_MH.p.head<2>().norm(), 1e-9);
  EXPECT_LT(math::log_so3<double>(s.X_MH.R).norm(), 1e-9);
  // In steady state the hand pushes exactly what the recentering spring pulls.
  EXPECT_NEAR(s.tau_H.z(), 50.0 * s.X_MH.p.z(), 0.05);
}

// Largest |coordinate i| of the handle position over [t0, t1).
double peak(const Trajectory& run, int i, double t0, double t1) {
  double m = 0.0;
  for (double t = t0; t < t1; t += kDt) m = std::max(m, std::abs(run.at(t).X_MH.p[i]));
  return m;
}

TEST(SimulatedOperator, PaperLikeOperatorCouplesYZAndRotationIntoTranslation) {
  OperatorParams p = paper_like_operator();
  p.noise_force_N = 0.0;
  p.noise_torque_Nm = 0.0;
  const Trajectory z = simulate(p, scenario_of(kHoldZ), 7.0);
  EXPECT_GT(z.at(5.9).X_MH.p.z(), 0.035);
  // y follows z (the paper's y<->z coupling), then the operator slowly corrects it.
  const double y_peak = peak(z, 1, 0.5, 7.0);
  EXPECT_GT(y_peak, 0.2 * 0.05);
  EXPECT_LT(y_peak, 0.6 * 0.05);
  EXPECT_LT(std::abs(z.at(6.9).X_MH.p.y()), 0.5 * y_peak);
  EXPECT_LT(peak(z, 0, 0.5, 7.0), 0.5 * y_peak);

  const Trajectory roll = simulate(p, scenario_of(kHoldRoll), 7.0);
  EXPECT_GT(math::log_so3<double>(roll.at(5.9).X_MH.R).x(), 0.2);
  EXPECT_GT(peak(roll, 0, 0.5, 7.0), 3e-3);
  EXPECT_GT(peak(roll, 1, 0.5, 7.0), 3e-3);
  EXPECT_LT(peak(roll, 2, 0.5, 7.0), 1e-3);

  // The perfect operator does none of this.
  const Trajectory perfect = simulate(perfect_operator(), scenario_of(kHoldRoll), 7.0);
  EXPECT_LT(peak(perfect, 0, 0.5, 7.0) + peak(perfect, 1, 0.5, 7.0), 1e-9);
}

TEST(SimulatedOperator, PushIsFeedForwardAndReleaseLetsGo) {
  const Scenario s = scenario_of(R"(
name: push
duration_s: 30
intents:
  - {start_s: 0, end_s: 15, kind: push, axis: 0, value: 5, ramp_s: 0.2}
  - {start_s: 15, end_s: 30, kind: release}
)");
  const Trajectory run = simulate(perfect_operator(), s, 30.0);
  // Push against the 50 N/m spring; the arm's damping does not matter at rest.
  EXPECT_NEAR(run.at(14.7).X_MH.p.x(), 0.1, 2e-3);
  EXPECT_NEAR(run.at(14.7).tau_H.x(), 5.0, 0.05);
  // Hand off: the device recenters alone (admittance 10 kg, 5 N s/m: slow and ringing).
  EXPECT_EQ(run.at(20.0).tau_H, Wrench::Zero());
  EXPECT_LT(std::abs(run.at(29.9).X_MH.p.x()), 0.01);

  SimulatedOperator op(paper_like_operator(), s);
  EXPECT_TRUE(op.grasping(1.0));
  EXPECT_FALSE(op.grasping(16.0));
  EXPECT_EQ(op.active_wrench_H(16.0, HandleState{}), Wrench::Zero());
}

TEST(SimulatedOperator, NoiseHasTheConfiguredStdDev) {
  OperatorParams p = paper_like_operator();
  p.seed = 7;
  SimulatedOperator op(p, scenario_of("{name: idle, duration_s: 100, intents: []}"));
  const HandleState idle;
  double sum2_f = 0.0, sum2_t = 0.0;
  const int n = 40000;  // 40 s, ~400 correlation times
  for (int k = 0; k < n; ++k) {
    const Wrench w = op.active_wrench_H(k * kDt, idle);
    sum2_f += w.head<3>().squaredNorm() / 3.0;
    sum2_t += w.tail<3>().squaredNorm() / 3.0;
  }
  EXPECT_NEAR(std::sqrt(sum2_f / n), p.noise_force_N, 0.25 * p.noise_force_N);
  EXPECT_NEAR(std::sqrt(sum2_t / n), p.noise_torque_Nm, 0.25 * p.noise_torque_Nm);
}

TEST(HapticArm, ReleasedHandleWithRecenteringSpringReturnsToIdle) {
  HapticArm arm(AdmittanceParams{}, paper_like_operator());
  arm.set_grasped(false);
  HandleState start;
  start.X_MH.p = Vec3(0.04, -0.03, 0.05);
  start.X_MH.R = math::exp_so3<double>(Vec3(0.1, -0.2, 0.3));
  arm.reset(start);
  double max_late = 0.0;
  for (int k = 0; k < 40000; ++k) {
    arm.step(kDt, Wrench::Constant(100.0) /* ignored: hand off */, recentering_M(arm.state()));
    if (k > 39000) max_late = std::max(max_late, arm.state().X_MH.p.norm());
  }
  EXPECT_LT(max_late, 1e-4);
  EXPECT_LT(math::log_so3<double>(arm.state().X_MH.R).norm(), 1e-4);
  EXPECT_EQ(arm.state().tau_H, Wrench::Zero());
}

TEST(HapticArm, DampingDissipatesEnergy) {
  for (bool grasped : {false, true}) {
    HapticArm arm(AdmittanceParams{}, paper_like_operator());
    arm.set_grasped(grasped);
    HandleState start;
    start.V_H << 0.2, -0.1, 0.3, 1.0, 0.5, -2.0;
    arm.reset(start);
    const double e0 = arm.kinetic_energy_J();
    double prev = e0;
    for (int k = 0; k < 20000; ++k) {
      arm.step(kDt, Wrench::Zero(), Wrench::Zero());
      const double e = arm.kinetic_energy_J();
      ASSERT_LE(e, prev) << "step " << k;
      prev = e;
    }
    EXPECT_LT(prev, 1e-6 * e0);
    // It coasted somewhere: no spring, so it does not come back.
    EXPECT_GT(arm.state().X_MH.p.norm(), 0.05);
  }
}

TEST(HapticArm, InteractionWrenchFollowsEquationOne) {
  // Constant human push, no feedback: steady velocity act / (D_H + D_adm), and the handle
  // reads the part of the push not absorbed by the arm's own damping.
  const OperatorParams human = paper_like_operator();
  const AdmittanceParams adm;
  HapticArm arm(adm, human);
  Wrench act;
  act << 3.0, 0, 0, 0, 0, 0.2;
  for (int k = 0; k < 30000; ++k) arm.step(kDt, act, Wrench::Zero());
  const Vec6 V_expected = act.cwiseQuotient(human.D_H + adm.D_adm);
  // Body twist: constant yaw rate, so the body-frame velocity stays along x_H.
  EXPECT_NEAR(arm.state().V_H[0], V_expected[0], 1e-6);
  EXPECT_NEAR(arm.state().V_H[5], V_expected[5], 1e-6);
  const Wrench tau_expected = adm.D_adm.cwiseProduct(V_expected);
  EXPECT_NEAR(arm.state().tau_H[0], tau_expected[0], 1e-6);
  EXPECT_NEAR(arm.state().tau_H[5], tau_expected[5], 1e-6);
}

}  // namespace
}  // namespace teleop::sim
