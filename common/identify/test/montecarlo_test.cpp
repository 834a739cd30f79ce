// Monte Carlo acceptance of the identification accuracy on synthetic data.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "identify/test/synthetic.hpp"
#include "stats/percentiles.hpp"

using namespace teleop::identify;
namespace syn = teleop::identify::synthetic;

namespace {

const syn::AdmittanceTruth kAdm;
const syn::ImpedanceTruth kImp;

// Relative errors of every identified parameter (12 for admittance, 18 for impedance).
std::vector<double> rel_errors(const IdentificationResult& r) {
  std::vector<double> e;
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(r.axes[i].identifiable) << "axis " << i << ": " << r.axes[i].reason;
    if (r.side == Side::kAdmittance) {
      e.push_back(std::abs(r.axes[i].M.value / kAdm.M(i) - 1));
      e.push_back(std::abs(r.axes[i].D.value / kAdm.D(i) - 1));
    } else {
      e.push_back(std::abs(r.axes[i].M.value / kImp.M(i) - 1));
      e.push_back(std::abs(r.axes[i].D.value / kImp.D(i) - 1));
      e.push_back(std::abs(r.axes[i].K.value / kImp.K(i) - 1));
    }
  }
  return e;
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

Options fast_options() {
  Options o;
  o.bootstrap_samples = 0;
  o.num_threads = 2;
  return o;
}

}  // namespace

// 20 Monte Carlo trials at 30 dB output SNR, exact input: mean error < 1 %, p95 < 2 %.
TEST(IdentifyMonteCarlo, MonteCarloAt30dBExactInput) {
  std::vector<double> errors;
  for (unsigned trial = 0; trial < 20; ++trial) {
    syn::Spec spec;
    spec.dt = 5e-3;
    spec.duration = 30.0;
    spec.output_snr_db = 30.0;
    spec.seed = 100 + trial;
    for (double e : rel_errors(identify_admittance(syn::make_admittance(spec, kAdm), fast_options())))
      errors.push_back(e);
    for (double e : rel_errors(identify_impedance(syn::make_impedance(spec, kImp), fast_options())))
      errors.push_back(e);
  }
  std::sort(errors.begin(), errors.end());
  double mean = 0.0;
  for (double e : errors) mean += e / errors.size();
  const double p95 = teleop::stats::nearest_rank(errors, 0.95);  // errors sorted above
  std::printf("30 dB, %zu estimates: mean |error| %.4f %%, p95 %.4f %%, max %.4f %%\n",
              errors.size(), 100 * mean, 100 * p95, 100 * errors.back());
  EXPECT_LT(mean, 0.01);
  EXPECT_LT(p95, 0.02);
}

// Noise on both the logged input and the output at 20 dB: mean error < 3 %.
TEST(IdentifyMonteCarlo, NoiseOnBothSignalsAt20dB) {
  std::vector<double> errors;
  for (unsigned trial = 0; trial < 5; ++trial) {
    syn::Spec spec;
    spec.dt = 2e-3;
    spec.duration = 30.0;
    spec.output_snr_db = 20.0;
    spec.input_snr_db = 20.0;
    spec.seed = 200 + trial;
    for (double e : rel_errors(identify_admittance(syn::make_admittance(spec, kAdm), fast_options())))
      errors.push_back(e);
    for (double e : rel_errors(identify_impedance(syn::make_impedance(spec, kImp), fast_options())))
      errors.push_back(e);
  }
  double mean = 0.0;
  for (double e : errors) mean += e / errors.size();
  std::printf("20 dB both signals, %zu estimates: mean |error| %.3f %%, max %.3f %%\n",
              errors.size(), 100 * mean, 100 * max_of(errors));
  EXPECT_LT(mean, 0.03);
}

