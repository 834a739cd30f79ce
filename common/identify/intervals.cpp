#include "identify/detail/intervals.hpp"

#include <algorithm>
#include <memory>
#include <random>
#include <sstream>

namespace teleop::identify::detail {
namespace {

// Segment bootstrap, linearised: each replicate draws whole segments with replacement and
// takes one Gauss-Newton step from the full fit on them (the initial states of the drawn
// segments re-optimised, i.e. eliminated), delta = -(sum H_i)^-1 sum g_i. Whole segments
// carry their own input noise and its effect on the output, which the covariance does not
// see. Returns the spread of the log parameters, corrected by n/(n-1) for n segments.
template <int P>
std::array<double, P> segment_bootstrap(const std::vector<SegmentFactor<P>>& f,
                                        const Options& opt, Side side, int axis) {
  std::mt19937_64 rng(opt.bootstrap_seed * 1000003ull + static_cast<unsigned>(side) * 101ull +
                      static_cast<unsigned>(axis));
  std::uniform_int_distribution<std::size_t> pick(0, f.size() - 1);
  Eigen::Matrix<double, P, 1> mean = Eigen::Matrix<double, P, 1>::Zero();
  Eigen::Matrix<double, P, 1> sq = Eigen::Matrix<double, P, 1>::Zero();
  int used = 0;
  for (int b = 0; b < opt.bootstrap_samples; ++b) {
    Eigen::Matrix<double, P, P> H = Eigen::Matrix<double, P, P>::Zero();
    Eigen::Matrix<double, P, 1> g = Eigen::Matrix<double, P, 1>::Zero();
    for (std::size_t i = 0; i < f.size(); ++i) {
      const auto& s = f[pick(rng)];
      H += s.H;
      g += s.g;
    }
    const Eigen::LDLT<Eigen::Matrix<double, P, P>> ldlt(H);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) continue;  // a degenerate draw
    const Eigen::Matrix<double, P, 1> step = -ldlt.solve(g);
    mean += step;
    sq += step.cwiseProduct(step);
    ++used;
  }
  std::array<double, P> sd{};
  const double n_seg = static_cast<double>(f.size());
  for (int i = 0; i < P; ++i) {
    const double m = used > 0 ? mean(i) / used : 0.0;
    const double var = used > 1 ? (sq(i) - used * m * m) / (used - 1) : 0.0;
    sd[i] = std::sqrt(std::max(0.0, var) * n_seg / std::max(1.0, n_seg - 1.0));
  }
  return sd;
}

// Two-sided 95 % quantile of Student's t with nu degrees of freedom (Cornish-Fisher
// expansion about the normal quantile; within 1e-3 of the table for nu >= 3).
double student_t975(std::size_t nu_count) {
  const double z = 1.959963984540054;
  if (nu_count == 0) return z;
  const double nu = static_cast<double>(nu_count), z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * nu) + (5 * z5 + 16 * z3 + 3 * z) / (96 * nu * nu) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * nu * nu * nu);
}

}  // namespace

template <int NX>
bool segment_factors(const AxisSeries& series, const std::vector<Segment>& segs, int axis,
                     double dt, double delta, const AxisFit<NX>& fit,
                     std::vector<SegmentFactor<NX + 1>>& out) {
  constexpr int P = NX + 1, W = NX + P + 1;
  out.resize(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    std::unique_ptr<ceres::CostFunction> cost(
        SegmentCost<NX>::Create(&series, segs[i], axis, dt, delta));
    const std::size_t m = segs[i].len;
    std::vector<double> res(m), jt(m * P), jx(m * NX);
    double* jac[2] = {jt.data(), jx.data()};
    const double* params[2] = {fit.log_theta.data(), fit.x0[i].data()};
    if (!cost->Evaluate(params, res.data(), jac)) return false;
    Eigen::Matrix<double, Eigen::Dynamic, W> A(m, W);
    for (std::size_t k = 0; k < m; ++k) {
      for (int c = 0; c < NX; ++c) A(k, c) = jx[k * NX + c];
      for (int c = 0; c < P; ++c) A(k, NX + c) = jt[k * P + c];
      A(k, W - 1) = res[k];
    }
    const Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, W>> qr(A);
    const Eigen::Matrix<double, W, W> R =
        qr.matrixQR().topRows(W).template triangularView<Eigen::Upper>();
    const Eigen::Matrix<double, P, P> R_tt = R.template block<P, P>(NX, NX);
    out[i].H = R_tt.transpose() * R_tt;
    out[i].g = R_tt.transpose() * R.template block<P, 1>(NX, W - 1);
  }
  return true;
}

template <int NX>
std::string covariance_intervals(const std::vector<SegmentFactor<NX + 1>>& factors,
                                 std::size_t n_residuals, std::size_t n_segments,
                                 const AxisFit<NX>& fit, const Options& opt,
                                 ParameterEstimate* const* est, double* sd_log) {
  constexpr int P = NX + 1;
  Eigen::Matrix<double, P, P> H = Eigen::Matrix<double, P, P>::Zero();
  for (const auto& f : factors) H += f.H;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, P, P>> eig(H);
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(P - 1)))
    return "not identifiable: Fisher information is singular; the axis is not excited enough";
  const Eigen::Matrix<double, P, P> H_inv = eig.eigenvectors() *
                                            eig.eigenvalues().cwiseInverse().asDiagonal() *
                                            eig.eigenvectors().transpose();
  // Covariance from the residual variance (white-noise assumption).
  const double n_res = static_cast<double>(n_residuals);
  const double dof = n_res - P - NX * static_cast<double>(n_segments);
  const double s2 = 2.0 * fit.summary.final_cost / std::max(1.0, dof);
  for (int i = 0; i < P; ++i) sd_log[i] = std::sqrt(std::max(0.0, H_inv(i, i)) * s2);
  for (int i = 0; i < P; ++i) {
    const double v = std::exp(fit.log_theta[i]);
    const double half = student_t975(n_segments - 1) * sd_log[i];
    *est[i] = {v, v * sd_log[i], v * std::exp(-half), v * std::exp(half)};
  }
  for (int i = 0; i < P; ++i) {
    if (!(sd_log[i] <= opt.max_relative_std_error)) {
      std::ostringstream os;
      os << "not identifiable: Fisher information too small for " << kParamNames[i]
         << ": relative std error " << sd_log[i] << " > Options::max_relative_std_error "
         << opt.max_relative_std_error;
      return os.str();
    }
  }
  return {};
}

template <int NX>
std::string bootstrap_intervals(const std::vector<SegmentFactor<NX + 1>>& factors,
                                std::size_t n_segments, const AxisFit<NX>& fit,
                                const Options& opt, Side side, int axis, const double* sd_log,
                                ParameterEstimate* const* est) {
  constexpr int P = NX + 1;
  const auto sd_boot = segment_bootstrap<P>(factors, opt, side, axis);
  // Normal interval on the log scale with the bootstrap spread and a Student t quantile
  // for the n segments (the spread is estimated from n clusters), never narrower than the
  // covariance interval.
  for (int i = 0; i < P; ++i) {
    // The bootstrap sees what the covariance misses (input noise): an axis whose spread is
    // that large says nothing, however small its covariance.
    if (!(sd_boot[i] <= opt.max_relative_std_error)) {
      std::ostringstream os;
      os << "not identifiable: bootstrap spread of " << kParamNames[i] << " is " << sd_boot[i]
         << " (relative) > Options::max_relative_std_error " << opt.max_relative_std_error;
      return os.str();
    }
  }
  for (int i = 0; i < P; ++i) {
    const double half = student_t975(n_segments - 1) * std::max(sd_boot[i], sd_log[i]);
    const double v = std::exp(fit.log_theta[i]);
    est[i]->ci95_low = v * std::exp(-half);
    est[i]->ci95_high = v * std::exp(half);
  }
  return {};
}

template bool segment_factors<1>(const AxisSeries&, const std::vector<Segment>&, int, double,
                                 double, const AxisFit<1>&, std::vector<SegmentFactor<2>>&);
template bool segment_factors<2>(const AxisSeries&, const std::vector<Segment>&, int, double,
                                 double, const AxisFit<2>&, std::vector<SegmentFactor<3>>&);
template std::string covariance_intervals<1>(const std::vector<SegmentFactor<2>>&, std::size_t,
                                             std::size_t, const AxisFit<1>&, const Options&,
                                             ParameterEstimate* const*, double*);
template std::string covariance_intervals<2>(const std::vector<SegmentFactor<3>>&, std::size_t,
                                             std::size_t, const AxisFit<2>&, const Options&,
                                             ParameterEstimate* const*, double*);
template std::string bootstrap_intervals<1>(const std::vector<SegmentFactor<2>>&, std::size_t,
                                            const AxisFit<1>&, const Options&, Side, int,
                                            const double*, ParameterEstimate* const*);
template std::string bootstrap_intervals<2>(const std::vector<SegmentFactor<3>>&, std::size_t,
                                            const AxisFit<2>&, const Options&, Side, int,
                                            const double*, ParameterEstimate* const*);

}  // namespace teleop::identify::detail
