// Full-size coverage Monte Carlo of the 95 % intervals (see test/coverage.hpp): drawn
// parameter sets, seeds and SNRs, noise on output and input, both sides.
// Usage: identify_coverage_bench [trials=100] [duration_s=60] [bootstrap=400] [threads=2] [seed=1]

#include <cstdio>
#include <cstdlib>

#include "identify/test/coverage.hpp"

int main(int argc, char** argv) {
  teleop::identify::synthetic::CoverageSpec spec;
  spec.trials = argc > 1 ? std::atoi(argv[1]) : 100;
  spec.duration = argc > 2 ? std::atof(argv[2]) : 60.0;
  spec.bootstrap_samples = argc > 3 ? std::atoi(argv[3]) : 400;
  spec.threads = argc > 4 ? std::atoi(argv[4]) : 2;
  spec.seed = argc > 5 ? static_cast<unsigned>(std::atoi(argv[5])) : 1u;
  if (spec.trials < 1 || !(spec.duration > 0) || spec.bootstrap_samples < 0 || spec.threads < 1) {
    std::fprintf(stderr, "usage: identify_coverage_bench [trials] [duration_s] [bootstrap] [threads] [seed]\n");
    return 2;
  }
  std::printf("coverage Monte Carlo: %d trials x 6 axes per class, %.0f s each, SNR %.0f-%.0f dB on output "
              "and input, bootstrap %d, seed %u\n",
              spec.trials, spec.duration, spec.snr_min_db, spec.snr_max_db, spec.bootstrap_samples, spec.seed);
  const auto r = teleop::identify::synthetic::run_coverage(spec);
  std::printf("%s%.1f s\n", r.table().c_str(), r.seconds);
  return 0;
}
