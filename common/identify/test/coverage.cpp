#include "identify/test/coverage.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

namespace teleop::identify::synthetic {
namespace {

// Log-uniform factor in [lo, hi].
double factor(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(std::log(lo), std::log(hi));
  return std::exp(u(rng));
}

void count(ClassCoverage& c, const ParameterEstimate& e, double truth, bool identifiable) {
  if (!identifiable) {
    ++c.refused;
    return;
  }
  ++c.intervals;
  if (e.ci95_low <= truth && truth <= e.ci95_high) ++c.covered;
  const double half = 0.5 * (std::log(e.ci95_high) - std::log(e.ci95_low));
  const double err = std::log(e.value) - std::log(truth);
  c.sum_half_log += half;
  c.sum_err2_log += err * err;
}

}  // namespace

double ClassCoverage::width_ratio() const {
  if (intervals == 0) return 0.0;
  const double rms = std::sqrt(sum_err2_log / intervals);
  return rms > 0 ? (sum_half_log / intervals) / (1.959964 * rms) : 0.0;
}

std::string CoverageResult::table() const {
  std::ostringstream os;
  os << "class   intervals  covered  coverage  refused  mean half-width [%]  rms error [%]  width ratio\n";
  for (const auto& c : cls) {
    char line[200];
    std::snprintf(line, sizeof line, "%-7s %9d %8d %9.3f %8d %20.4f %14.4f %12.2f\n", c.name, c.intervals,
                  c.covered, c.coverage(), c.refused, c.intervals ? 100 * c.sum_half_log / c.intervals : 0.0,
                  c.intervals ? 100 * std::sqrt(c.sum_err2_log / c.intervals) : 0.0, c.width_ratio());
    os << line;
  }
  return os.str();
}

CoverageResult run_coverage(const CoverageSpec& spec) {
  CoverageResult out;
  const char* names[5] = {"M_adm", "D_adm", "M_v", "D_v", "K_v"};
  for (int i = 0; i < 5; ++i) out.cls[i].name = names[i];
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> snr(spec.snr_min_db, spec.snr_max_db);
  Options opt;
  opt.bootstrap_samples = spec.bootstrap_samples;
  opt.num_threads = spec.threads;
  const auto t0 = std::chrono::steady_clock::now();
  for (int trial = 0; trial < spec.trials; ++trial) {
    // Reference values only set the scale; every axis gets its own draw: masses 0.6-1.4x,
    // damping and stiffness 0.5-2x (both sides of the reference).
    AdmittanceTruth at;
    ImpedanceTruth it;
    for (int a = 0; a < 6; ++a) {
      at.M(a) *= factor(rng, 0.6, 1.4);
      at.D(a) *= factor(rng, 0.5, 2.0);
      it.M(a) *= factor(rng, 0.6, 1.4);
      it.D(a) *= factor(rng, 0.5, 2.0);
      it.K(a) *= factor(rng, 0.5, 2.0);
    }
    Spec s;
    s.duration = spec.duration;
    s.seed = spec.seed * 7919u + static_cast<unsigned>(trial);
    s.output_snr_db = snr(rng);
    s.input_snr_db = snr(rng);
    const IdentificationResult ra = identify_admittance(make_admittance(s, at), opt);
    s.output_snr_db = snr(rng);
    s.input_snr_db = snr(rng);
    const IdentificationResult rv = identify_impedance(make_impedance(s, it), opt);
    for (int a = 0; a < 6; ++a) {
      count(out.cls[0], ra.axes[a].M, at.M(a), ra.axes[a].identifiable);
      count(out.cls[1], ra.axes[a].D, at.D(a), ra.axes[a].identifiable);
      count(out.cls[2], rv.axes[a].M, it.M(a), rv.axes[a].identifiable);
      count(out.cls[3], rv.axes[a].D, it.D(a), rv.axes[a].identifiable);
      count(out.cls[4], rv.axes[a].K, it.K(a), rv.axes[a].identifiable);
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace teleop::identify::synthetic
