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
  Vec6 V = Vec6::Zero();
  const double h = spec.dt / spec.substeps;
  auto f = [&](const Vec6& u, const Vec6& v) {
    return control::admittance_acceleration<double>(truth.M, truth.D, v, u, Vec6::Zero());
  };
  // The input is evaluated once per RK4 node (start, middle, end; the end is the next
  // start): the multisine dominates the cost of generating the data.
  Vec6 tau_H = human(0.0), tau_fb = feedback(0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k * spec.dt;
    d.V_H[k] = V;
    d.tau_H[k] = tau_H;
    d.tau_fb[k] = tau_fb;
    Vec6 u0 = tau_H + tau_fb;
    for (int s = 0; s < spec.substeps; ++s) {
      const double ts = t + s * h;
      const Vec6 um = human(ts + h / 2) + feedback(ts + h / 2);
      tau_H = human(ts + h);
      tau_fb = feedback(ts + h);
      const Vec6 u1 = tau_H + tau_fb;
      const Vec6 k1 = f(u0, V), k2 = f(um, V + h / 2 * k1);
      const Vec6 k3 = f(um, V + h / 2 * k2), k4 = f(u1, V + h * k3);
      V += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      u0 = u1;
    }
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
  Vec6 p = Vec6::Zero(), v = Vec6::Zero();
  const double h = spec.dt / spec.substeps;
  auto acc = [&](const Vec6& u, const Vec6& pose, const Vec6& twist) {
    control::TrackingError e;
    e.e_p = pose.head<3>();
    e.e_R = pose.tail<3>();
    e.e_v = twist.head<3>();
    e.e_w = twist.tail<3>();
    return control::impedance_acceleration<double>(truth.M, truth.D, truth.K, e, u);
  };
  Vec6 u0 = contact(0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = k * spec.dt;
    d.e_pose[k] = p;
    d.e_twist[k] = v;
    d.tau_ext[k] = u0;
    for (int s = 0; s < spec.substeps; ++s) {
      const double ts = t + s * h;
      const Vec6 um = contact(ts + h / 2), u1 = contact(ts + h);
      const Vec6 a1 = acc(u0, p, v);
      const Vec6 p2 = p + h / 2 * v, v2 = v + h / 2 * a1;
      const Vec6 a2 = acc(um, p2, v2);
      const Vec6 p3 = p + h / 2 * v2, v3 = v + h / 2 * a2;
      const Vec6 a3 = acc(um, p3, v3);
      const Vec6 p4 = p + h * v3, v4 = v + h * a3;
      const Vec6 a4 = acc(u1, p4, v4);
      u0 = u1;
      p += h / 6 * (v + 2 * v2 + 2 * v3 + v4);
      v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    }
  }
  add_noise(d.e_pose, spec.output_snr_db, rng);
  add_noise(d.e_twist, spec.output_snr_db, rng);
  add_outliers(d.e_pose, spec, rng);
  add_noise(d.tau_ext, spec.input_snr_db, rng);
  return d;
}

}  // namespace teleop::identify::synthetic
