#pragma once
// Coverage Monte Carlo of the reported 95 % intervals: many seeds and parameter sets drawn
// around a reference (not one fixed truth), noise on the logged output and on the logged
// input, both sides. Per parameter class (M_adm, D_adm, M_v, D_v, K_v) it counts how often
// the interval contains the truth and compares the reported width with the empirical
// spread of the estimates. Shared by identify_coverage_test (reduced, seeded) and
// identify_coverage_bench (full size).

#include <string>

#include "identify/test/synthetic.hpp"

namespace teleop::identify::synthetic {

struct CoverageSpec {
  int trials = 10;               // each trial: one drawn parameter set, both sides, 6 axes
  double duration = 30.0;        // [s] per trial
  double snr_min_db = 20.0;      // output and input SNR drawn uniformly per trial and signal
  double snr_max_db = 35.0;
  int bootstrap_samples = 400;   // 0: covariance interval
  int threads = 1;
  unsigned seed = 1;
};

struct ClassCoverage {
  const char* name = "";
  int intervals = 0, covered = 0, refused = 0;
  double sum_half_log = 0.0;     // sum of reported half-widths, log scale
  double sum_err2_log = 0.0;     // sum of squared log errors
  double coverage() const { return intervals ? double(covered) / intervals : 0.0; }
  // Mean reported half-width over 1.96 x the RMS error (1 = honest width).
  double width_ratio() const;
};

struct CoverageResult {
  ClassCoverage cls[5];          // M_adm, D_adm, M_v, D_v, K_v
  double seconds = 0.0;          // wall time of the fits
  std::string table() const;
};

CoverageResult run_coverage(const CoverageSpec& spec);

}  // namespace teleop::identify::synthetic
