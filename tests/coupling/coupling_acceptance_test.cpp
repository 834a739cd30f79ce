// Acceptance of the decoupling aids, in lockstep with the deploy/ scenarios:
//   * a perfect operator gives ~0 off-axis ratio for every method;
//   * the paper-like coupled operator shows the coupling clearly with the plain method;
//   * the best aid (adaptive + snap) cuts the mean off-axis ratio >= 5x on the single-axis
//     scenario over 5 seeds x 5 trials, with on-axis time to speed < 10 % longer;
//   * on the diagonal (multi-axis) task the best aid keeps the intended direction within
//     5 deg, while an aid that forbids multi-axis motion (translation-only lock) is caught.

#include <gtest/gtest.h>

#include <cstdio>

#include "coupling_eval.hpp"

namespace teleop::coupling_eval {
namespace {

constexpr int kSeeds = 5;
constexpr int kTrials = 5;
constexpr Method kBest = Method::kAdaptiveSnap;

const sim::Scenario& omni() {
  static const sim::Scenario s = load("deploy/scenarios/omnidirectional.yaml");
  return s;
}
const sim::Scenario& diagonal() {
  static const sim::Scenario s = load("deploy/scenarios/diagonal.yaml");
  return s;
}

std::vector<RunResult> runs(const sim::Scenario& s, Method m, const std::string& operator_model,
                            int seeds, int trials) {
  std::vector<RunResult> out;
  for (int seed = 1; seed <= seeds; ++seed) {
    RunOptions o;
    o.operator_model = operator_model;
    o.seed = static_cast<std::uint64_t>(seed);
    o.trials = trials;
    out.push_back(run(s, m, o));
  }
  return out;
}

double mean_time_to_speed(const station::CouplingSummary& s) {
  double sum = 0.0;
  int n = 0;
  for (int a = 0; a < 6; ++a) {
    if (s.axis(a).timed_segments == 0) continue;
    sum += s.axis(a).time_to_speed_mean;
    ++n;
  }
  return n > 0 ? sum / n : -1.0;
}

TEST(Coupling, PerfectOperatorHasNoOffAxisMotionWithAnyMethod) {
  for (Method m : kAllMethods) {
    const station::CouplingSummary s =
        summarise(runs(omni(), m, "perfect", 1, 1));
    // Rotation locked: its segments have no on-axis motion, hence no defined ratio.
    EXPECT_EQ(s.segments(), m == Method::kLockTranslation ? 6u : 12u) << name(m);
    std::printf("perfect operator, %s: mean off-axis ratio %.4f\n", name(m), s.mean_ratio_all());
    // Not exactly 0 for the plain method: the handle still moves a little from the previous
    // axis (pitch/yaw right after a rotation hold: ~0.07), which no operator effort causes.
    EXPECT_LT(s.mean_ratio_all(), 0.035) << name(m);
    for (int a = 0; a < 3; ++a) EXPECT_LT(s.axis(a).ratio_all_mean, 0.02) << name(m) << " " << a;
  }
}

TEST(Coupling, BestAidCutsCouplingFiveFoldWithoutSlowingTheIntendedAxis) {
  const station::CouplingSummary plain =
      summarise(runs(omni(), Method::kPlain, "paper_like", kSeeds, kTrials));
  const station::CouplingSummary best =
      summarise(runs(omni(), kBest, "paper_like", kSeeds, kTrials));
  ASSERT_EQ(plain.segments(), 12u * kSeeds * kTrials);
  ASSERT_EQ(best.segments(), 12u * kSeeds * kTrials);
  const double r_plain = plain.mean_ratio_all();
  const double r_best = best.mean_ratio_all();
  const double tts_plain = mean_time_to_speed(plain);
  const double tts_best = mean_time_to_speed(best);
  std::printf("mean off-axis ratio: plain %.4f, %s %.4f (%.1fx); time to speed %.3f s vs %.3f s\n",
              r_plain, name(kBest), r_best, r_plain / r_best, tts_plain, tts_best);
  // The paper's finding, reproduced: y <-> z leaks during translation, x/y during rotation.
  EXPECT_GT(plain.axis(1).ratio_same_mean, 0.1);
  EXPECT_GT(plain.axis(2).ratio_same_mean, 0.1);
  for (int a = 3; a < 6; ++a) EXPECT_GT(plain.axis(a).ratio_cross_mean, 0.01) << a;
  EXPECT_GT(r_plain, 0.05);
  EXPECT_GE(r_plain / r_best, 5.0);
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(plain.axis(a).timed_segments, plain.axis(a).segments) << a;
    EXPECT_EQ(best.axis(a).timed_segments, best.axis(a).segments) << a;
    EXPECT_LT(best.axis(a).time_to_speed_mean, 1.1 * plain.axis(a).time_to_speed_mean) << a;
  }
}

TEST(Coupling, MultiAxisTaskKeepsItsDirectionAndALockIsCaught) {
  const std::vector<RunResult> plain =
      runs(diagonal(), Method::kPlain, "paper_like", kSeeds, 1);
  const std::vector<RunResult> best =
      runs(diagonal(), kBest, "paper_like", kSeeds, kTrials);
  const std::vector<RunResult> lock =
      runs(diagonal(), Method::kLockTranslation, "paper_like", 1, 1);
  std::printf("diagonal angle: plain mean %.2f max %.2f, %s mean %.2f max %.2f, lock max %.2f deg\n",
              mean_angle_deg(plain), max_angle_deg(plain), name(kBest), mean_angle_deg(best),
              max_angle_deg(best), max_angle_deg(lock));
  ASSERT_EQ(best.front().directions.size(), 5u * kTrials);
  EXPECT_LT(max_angle_deg(best), 5.0);
  // Still moving along the diagonal at about the plain method's speed.
  EXPECT_GT(mean_speed_fraction(best), 0.9 * mean_speed_fraction(plain));
  EXPECT_GT(max_angle_deg(lock), 20.0);  // x + yaw with yaw forbidden
}

}  // namespace
}  // namespace teleop::coupling_eval
