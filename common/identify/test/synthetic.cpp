#include "identify/test/synthetic.hpp"

#include <cmath>
#include <random>
#include <vector>

#include "control/models.hpp"

namespace teleop::identify::synthetic {
namespace {

// Sum of log-spaced sines per axis with random phases; rms as requested.
class Multisine {
 public:
  Multisine(const Spec& s, const Vec6& rms, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
    const int n = std::max(1, s.components);
    for (int i = 0; i < n; ++i) {
      const double f = n == 1 ? s.f_min_hz
                              : s.f_min_hz * std::pow(s.f_max_hz / s.f_min_hz, double(i) / (n - 1));
      omega_.push_back(2.0 * M_PI * f);
    }
    for (int a = 0; a < 6; ++a) {
      amp_(a) = rms(a) * std::sqrt(2.0 / n);
      for (int i = 0; i < n; ++i) phase_[a].push_back(phase(rng));
    }
  }
  Vec6 operator()(double t) const {
    Vec6 u = Vec6::Zero();
    for (int a = 0; a < 6; ++a)
      for (std::size_t i = 0; i < omega_.size(); ++i)
        u(a) += amp_(a) * std::sin(omega_[i] * t + phase_[a][i]);
    return u;
  }

 private:
  Vec6 amp_ = Vec6::Zero();
  std::vector<double> omega_;
  std::vector<double> phase_[6];
};

Vec6 rms_of(const std::vector<Vec6>& s) {
  Vec6 acc = Vec6::Zero();
  for (const auto& v : s) acc += v.cwiseProduct(v);
  return (acc / std::max<std::size_t>(1, s.size())).cwiseSqrt();
}

void add_noise(std::vector<Vec6>& s, double snr_db, std::mt19937_64& rng) {
  if (!std::isfinite(snr_db)) return;
  const Vec6 sigma = rms_of(s) / std::pow(10.0, snr_db / 20.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (auto& v : s)
    for (int a = 0; a < 6; ++a) v(a) += sigma(a) * n01(rng);
}

void add_outliers(std::vector<Vec6>& s, const Spec& spec, std::mt19937_64& rng) {
  if (spec.outlier_fraction <= 0.0) return;
  const Vec6 r = rms_of(s);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (auto& v : s)
    for (int a = 0; a < 6; ++a)
      if (u01(rng) < spec.outlier_fraction)
        v(a) += (u01(rng) < 0.5 ? -1.0 : 1.0) * spec.outlier_scale * r(a);
}

std::size_t samples(const Spec& s) {
  return static_cast<std::size_t>(std::llround(s.duration / s.dt));
}

}  // namespace

AdmittanceData make_admittance(const Spec& spec, const AdmittanceTruth& truth) {
  std::mt19937_64 rng(spec.seed);
  const Multisine human(spec, spec.input_rms, rng);
  const Multisine feedback(spec, 0.3 * spec.input_rms, rng);
  const std::size_t n = samples(spec);
  AdmittanceData d;
  d.dt = spec.dt;
  d.V_H.resize(n);
  d.tau_H.resize(n);
  d.tau_fb.resize(n);
  // The admittance device's own law (backward Euler at the log rate, input held over the
  // interval: what sim::HapticArm and a 1 kHz admittance controller render).
  const double h = spec.dt;
  Vec6 V = Vec6::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double t_mid = (k + 0.5) * h;
    d.V_H[k] = V;
    d.tau_H[k] = human(t_mid);
    d.tau_fb[k] = feedback(t_mid);
    const Vec6 u = d.tau_H[k] + d.tau_fb[k];
    V = (truth.M.cwiseProduct(V) + h * u).cwiseQuotient(truth.M + h * truth.D);
  }
  add_noise(d.V_H, spec.output_snr_db, rng);
  add_outliers(d.V_H, spec, rng);
  add_noise(d.tau_H, spec.input_snr_db, rng);
  add_noise(d.tau_fb, spec.input_snr_db, rng);
  return d;
}

ImpedanceData make_impedance(const Spec& spec, const ImpedanceTruth& truth) {
  std::mt19937_64 rng(spec.seed);
  const Multisine contact(spec, spec.input_rms, rng);
  const std::size_t n = samples(spec);
  ImpedanceData d;
  d.dt = spec.dt;
  d.e_pose.resize(n);
  d.e_twist.resize(n);
  d.tau_ext.resize(n);
  // The vehicle plant's own law (semi-implicit Euler at the log rate, the external wrench
  // held over the interval: what sim::Omav renders in ideal-impedance mode).
  const double h = spec.dt;
  Vec6 p = Vec6::Zero(), v = Vec6::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    d.e_pose[k] = p;
    d.e_twist[k] = v;
    d.tau_ext[k] = contact((k + 0.5) * h);
    control::TrackingError e;
    e.e_p = p.head<3>();
    e.e_R = p.tail<3>();
    e.e_v = v.head<3>();
    e.e_w = v.tail<3>();
    v += h * control::impedance_acceleration<double>(truth.M, truth.D, truth.K, e, d.tau_ext[k]);
    p += h * v;
  }
  add_noise(d.e_pose, spec.output_snr_db, rng);
  add_noise(d.e_twist, spec.output_snr_db, rng);
  add_outliers(d.e_pose, spec, rng);
  add_noise(d.tau_ext, spec.input_snr_db, rng);
  return d;
}

}  // namespace teleop::identify::synthetic
