// Calibration of the 95 % intervals with noise on both the logged input and the output,
// the case where the covariance alone is overconfident.
//
// Trials are fewer than a statistician would like, to keep the test near 15 s on 2 cores:
// 8 trials x (12 admittance + 18 impedance) = 240 independent intervals (every axis has its
// own phases and noise), at 25 bootstrap replicates each. With fixed seeds the outcome is
// deterministic; the binomial standard error of the coverage is about 1.4 %.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "identify/test/synthetic.hpp"

using namespace teleop::identify;
namespace syn = teleop::identify::synthetic;

TEST(IdentifyBootstrap, IntervalsCoverTheTruthAtNominalRate) {
  const syn::AdmittanceTruth at;
  const syn::ImpedanceTruth it;
  int n = 0, covered = 0, covered_by_covariance = 0;
  auto check = [&](const ParameterEstimate& e, double truth) {
    ++n;
    EXPECT_LE(e.ci95_low, e.value);
    EXPECT_GE(e.ci95_high, e.value);
    if (e.ci95_low <= truth && truth <= e.ci95_high) ++covered;
    if (std::abs(e.value - truth) <= 1.96 * e.std_error) ++covered_by_covariance;
  };
  for (unsigned trial = 0; trial < 8; ++trial) {
    syn::Spec spec;
    spec.dt = 5e-3;
    spec.duration = 40.0;
    spec.output_snr_db = 25.0;
    spec.input_snr_db = 25.0;
    spec.seed = 1000 + trial;
    Options opt;
    opt.segment_seconds = 2.0;  // 20 segments to resample
    opt.bootstrap_samples = 25;
    opt.bootstrap_seed = trial + 1;
    opt.num_threads = 2;
    const auto ra = identify_admittance(syn::make_admittance(spec, at), opt);
    const auto ri = identify_impedance(syn::make_impedance(spec, it), opt);
    ASSERT_TRUE(ra.bootstrap_used);
    for (int i = 0; i < 6; ++i) {
      ASSERT_TRUE(ra.axes[i].identifiable) << ra.axes[i].reason;
      ASSERT_TRUE(ri.axes[i].identifiable) << ri.axes[i].reason;
      check(ra.axes[i].M, at.M(i));
      check(ra.axes[i].D, at.D(i));
      check(ri.axes[i].M, it.M(i));
      check(ri.axes[i].D, it.D(i));
      check(ri.axes[i].K, it.K(i));
    }
  }
  const double coverage = double(covered) / n;
  std::printf("%d intervals: bootstrap coverage %.3f, covariance-only coverage %.3f\n", n,
              coverage, double(covered_by_covariance) / n);
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.99);
}
