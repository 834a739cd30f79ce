// Wall time of the identification (both sides, 6 axes, no bootstrap) at 1 kHz for series of
// 15, 30, 60 and 120 s, plus the parameter error, so speed is never bought with accuracy.
// Usage: identify_bench [repeats=3] [snr_db=30] [threads=1]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "identify/test/synthetic.hpp"

using namespace teleop::identify;

namespace {

double max_rel_error(const IdentificationResult& r, const Vec6& M, const Vec6& D, const Vec6* K) {
  double e = 0.0;
  for (int i = 0; i < 6; ++i) {
    if (!r.axes[i].identifiable) return 1e9;
    e = std::max(e, std::abs(r.axes[i].M.value / M(i) - 1));
    e = std::max(e, std::abs(r.axes[i].D.value / D(i) - 1));
    if (K) e = std::max(e, std::abs(r.axes[i].K.value / (*K)(i) - 1));
  }
  return e;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  const double snr = argc > 2 ? std::atof(argv[2]) : 30.0;
  const int threads = argc > 3 ? std::atoi(argv[3]) : 1;
  std::printf("identification, 1 kHz, 6 axes, output SNR %.0f dB, no bootstrap, %d thread(s), "
              "best of %d\n", snr, threads, repeats);
  // CPU time is reported beside wall time: on this shared 2-core machine the wall time
  // mostly measures the other jobs.
  std::printf("%8s %10s %10s %10s %10s %14s %14s\n", "len [s]", "admit [s]", "imped [s]",
              "total [s]", "cpu [s]", "admit max err", "imped max err");
  for (double len : {15.0, 30.0, 60.0, 120.0}) {
    synthetic::Spec spec;
    spec.duration = len;
    spec.output_snr_db = snr;
    const synthetic::AdmittanceTruth at;
    const synthetic::ImpedanceTruth it;
    const auto ad = synthetic::make_admittance(spec, at);
    const auto id = synthetic::make_impedance(spec, it);
    Options opt;
    opt.bootstrap_samples = 0;
    opt.num_threads = threads;
    double best_a = 1e9, best_i = 1e9, best_cpu = 1e9, ea = 0, ei = 0;
    for (int r = 0; r < repeats; ++r) {
      const std::clock_t c0 = std::clock();
      auto t0 = std::chrono::steady_clock::now();
      const auto ra = identify_admittance(ad, opt);
      auto t1 = std::chrono::steady_clock::now();
      const auto ri = identify_impedance(id, opt);
      auto t2 = std::chrono::steady_clock::now();
      best_cpu = std::min(best_cpu, double(std::clock() - c0) / CLOCKS_PER_SEC);
      best_a = std::min(best_a, std::chrono::duration<double>(t1 - t0).count());
      best_i = std::min(best_i, std::chrono::duration<double>(t2 - t1).count());
      ea = max_rel_error(ra, at.M, at.D, nullptr);
      ei = max_rel_error(ri, it.M, it.D, &it.K);
    }
    std::printf("%8.0f %10.3f %10.3f %10.3f %10.3f %13.3f%% %13.3f%%\n", len, best_a, best_i,
                best_a + best_i, best_cpu, 100 * ea, 100 * ei);
  }
  return 0;
}
