// Coverage of the reported 95 % intervals, reduced size for CI (seeded, deterministic):
// 10 trials x 6 axes = 60 intervals per parameter class, each trial with its own drawn
// parameter set (masses 0.6-1.4x, damping and stiffness 0.5-2x a reference), seeds and
// output and input SNR drawn in 20-35 dB. The full size is identify_coverage_bench.
//
// Tolerances: the target is >= 90 % coverage of a nominal 95 % interval. With 60 intervals
// the binomial standard error at a true 95 % is sqrt(0.95 * 0.05 / 60) = 2.8 %, so the test
// asserts >= 0.85 (the 90 % target minus ~2 standard errors): a method truly at 95 % passes,
// one at 75 % or below (the covariance intervals measured 10-13 % on real logs) fails. The
// width is honest when the mean reported half-width is within 2x of 1.96 x the RMS error
// (the rule).

#include <gtest/gtest.h>

#include <cstdio>

#include "identify/test/coverage.hpp"

namespace syn = teleop::identify::synthetic;

TEST(IdentifyCoverage, IntervalsContainTheTruthOnDrawnParameterSetsWithInputNoise) {
  syn::CoverageSpec spec;
  spec.trials = 10;
  spec.duration = 30.0;
  spec.threads = 2;
  spec.seed = 2026;
  const syn::CoverageResult r = syn::run_coverage(spec);
  std::printf("%s(%.1f s)\n", r.table().c_str(), r.seconds);
  for (const auto& c : r.cls) {
    EXPECT_EQ(c.refused, 0) << c.name << ": every drawn axis is excited";
    EXPECT_EQ(c.intervals, 60) << c.name;
    EXPECT_GE(c.coverage(), 0.85) << c.name;
    EXPECT_GE(c.width_ratio(), 0.5) << c.name << ": interval more than 2x too narrow";
    EXPECT_LE(c.width_ratio(), 2.0) << c.name << ": interval more than 2x too wide";
  }
}

// The covariance alone ignores the input noise; the bootstrap must do better on the same
// draws (a bootstrap that silently fell back to the covariance would fail here).
TEST(IdentifyCoverage, BootstrapWidensWhereTheCovarianceIsOverconfident) {
  syn::CoverageSpec spec;
  spec.trials = 4;
  spec.duration = 30.0;
  spec.threads = 2;
  spec.seed = 7;
  spec.snr_min_db = 20.0;
  spec.snr_max_db = 22.0;
  const syn::CoverageResult boot = syn::run_coverage(spec);
  spec.bootstrap_samples = 0;
  const syn::CoverageResult cov = syn::run_coverage(spec);
  std::printf("bootstrap:\n%scovariance:\n%s", boot.table().c_str(), cov.table().c_str());
  int wider = 0;
  for (int i = 0; i < 5; ++i) wider += boot.cls[i].sum_half_log > cov.cls[i].sum_half_log ? 1 : 0;
  EXPECT_GE(wider, 3);
}
