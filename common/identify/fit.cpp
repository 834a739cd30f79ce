#include "identify/detail/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "identify/detail/intervals.hpp"
#include "stats/percentiles.hpp"

namespace teleop::identify::detail {
namespace {

// The series at every `factor`-th sample, segment by segment, for the least-squares stage
// (inputs averaged over the coarse interval): a coarser step finds a nearby optimum at a
// fraction of the cost; the full-rate Huber stage then needs few iterations.
void decimate(const AxisSeries& a, const std::vector<Segment>& segs, std::size_t factor,
              AxisSeries& out, std::vector<Segment>& out_segs) {
  out = {};
  out_segs.clear();
  auto mean_over = [&](const std::vector<double>& v, std::size_t k, std::size_t end) {
    double acc = 0.0;
    for (std::size_t i = k; i < end; ++i) acc += v[i];
    return acc / static_cast<double>(end - k);
  };
  for (const auto& s : segs) {
    Segment d{out.y.size(), (s.len + factor - 1) / factor};
    for (std::size_t j = 0; j < d.len; ++j) {
      const std::size_t k = s.begin + j * factor, end = std::min(k + factor, s.begin + s.len);
      out.y.push_back(a.y[k]);
      if (!a.y_dot.empty()) out.y_dot.push_back(a.y_dot[k]);
      out.u.push_back(mean_over(a.u, k, end));
      if (!a.h.empty()) out.h.push_back(mean_over(a.h, k, end) * static_cast<double>(end - k));
      if (!a.b.empty()) out.b.push_back(mean_over(a.b, k, end));
      if (!a.c.empty()) out.c.push_back(mean_over(a.c, k, end));
    }
    out_segs.push_back(d);
  }
  out.max_substep = 0.0;  // the coarse stage steps each coarse interval at once, as with a uniform dt
}

// ---------------------------------------------------------------------------------------
// Equation-error start: least squares of u = m a + d v (+ k p) with accelerations from
// central differences of the measured velocity. Biased under noise, hence only a start.

double median(std::vector<double> v);

// Running median of 5 within each segment: logged spikes would otherwise dominate the
// finite-difference accelerations of the start (they are handled by Huber in the fit).
std::vector<double> despike(const std::vector<double>& x, const std::vector<Segment>& segs) {
  std::vector<double> out = x;
  for (const auto& s : segs)
    for (std::size_t k = s.begin + 2; k + 2 < s.begin + s.len; ++k) {
      double w[5] = {x[k - 2], x[k - 1], x[k], x[k + 1], x[k + 2]};
      out[k] = stats::quantile_in_place(w, w + 5, 0.5);  // the 3rd of 5
    }
  return out;
}

// h: simulation step of the first fit. The start is kept where that RK4 step is stable
// (|h lambda| <= 0.5), so the first evaluation cannot overflow.
template <int NX>
std::array<double, NX + 1> equation_error_start(const AxisSeries& a,
                                                 const std::vector<Segment>& segs, double dt,
                                                 double h) {
  constexpr int P = NX + 1;
  const std::vector<double> vel = despike((NX == 1) ? a.y : a.y_dot, segs);
  const std::vector<double> pos = NX == 2 ? despike(a.y, segs) : std::vector<double>{};
  // A 10 ms stencil: one-sample differences of noisy velocities are mostly noise.
  const auto s = static_cast<std::size_t>(std::max<long long>(1, std::llround(0.01 / dt)));
  std::vector<Eigen::Matrix<double, P, 1>> phis;
  std::vector<double> us;
  for (const auto& seg : segs) {
    for (std::size_t k = seg.begin + s; k + s < seg.begin + seg.len; ++k) {
      Eigen::Matrix<double, P, 1> phi;
      phi(0) = (vel[k + s] - vel[k - s]) / (2.0 * s * dt);
      if (NX == 2 && !a.c.empty()) phi(0) += a.c[k];
      phi(1) = vel[k];
      if constexpr (NX == 2) phi(2) = pos[k];
      phis.push_back(phi);
      us.push_back(a.u[k]);
    }
  }
  // Huber by iteratively reweighted least squares: a few passes are plenty for a start.
  Eigen::Matrix<double, P, 1> th = Eigen::Matrix<double, P, 1>::Zero();
  std::vector<double> w(us.size(), 1.0), r(us.size());
  for (int pass = 0; pass < 4; ++pass) {
    Eigen::Matrix<double, P, P> A = Eigen::Matrix<double, P, P>::Zero();
    Eigen::Matrix<double, P, 1> b = Eigen::Matrix<double, P, 1>::Zero();
    for (std::size_t i = 0; i < us.size(); ++i) {
      A += w[i] * phis[i] * phis[i].transpose();
      b += w[i] * phis[i] * us[i];
    }
    th = A.ldlt().solve(b);
    for (std::size_t i = 0; i < us.size(); ++i) r[i] = us[i] - phis[i].dot(th);
    std::vector<double> absr(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) absr[i] = std::abs(r[i]);
    const double delta = 1.345 * 1.4826 * median(absr);
    for (std::size_t i = 0; i < r.size(); ++i)
      w[i] = (delta > 0.0 && absr[i] > delta) ? delta / absr[i] : 1.0;
  }
  std::array<double, P> out{};
  // The log parametrisation needs a positive start; a sign flip from noise is repaired with
  // the magnitude, which the output-error fit then corrects.
  for (int i = 0; i < P; ++i) {
    double v = std::abs(th(i));
    if (!std::isfinite(v) || v < 1e-9) v = 1.0;
    out[i] = v;
  }
  out[0] = std::max(out[0], 2.0 * h * out[1]);
  if constexpr (NX == 2) out[0] = std::max(out[0], 4.0 * h * h * out[2]);
  return out;
}

double median(std::vector<double> v) { return stats::quantile_in_place(v, 0.5); }

class ProgressForwarder : public ceres::IterationCallback {
 public:
  ProgressForwarder(const Options& opt, Progress base) : opt_(opt), base_(base) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (opt_.progress) {
      Progress p = base_;
      p.iteration = s.iteration;
      p.cost = s.cost;
      opt_.progress(p);
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const Options& opt_;
  Progress base_;
};

// Solves one output-error problem over the segments; x0 holds one initial state per segment.
template <int NX>
void solve(const AxisSeries& series, const std::vector<Segment>& segs, int axis, double dt,
           double delta, const Options& opt, Progress base, AxisFit<NX>& fit) {
  ceres::Problem::Options popt;
  ceres::Problem problem(popt);
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    problem.AddResidualBlock(
        SegmentCost<NX>::Create(&series, segs[i], axis, dt, delta), nullptr,
        fit.log_theta.data(), fit.x0[i].data());
    ordering->AddElementToGroup(fit.x0[i].data(), 0);
  }
  ordering->AddElementToGroup(fit.log_theta.data(), 1);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.linear_solver_ordering.reset(ordering);
  so.max_num_iterations = opt.max_iterations;
  so.num_threads = std::max(1, opt.num_threads);
  so.function_tolerance = 1e-8;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-8;
  so.logging_type = ceres::SILENT;
  ProgressForwarder cb(opt, base);
  so.callbacks.push_back(&cb);
  ceres::Solve(so, &problem, &fit.summary);
}

// Excitation check before fitting: without input variance there is nothing to identify.
// Returns why the axis is not identifiable, or "".
std::string excitation_problem(const AxisSeries& series, const Options& opt) {
  const double mean = std::accumulate(series.u.begin(), series.u.end(), 0.0) / series.u.size();
  double var = 0.0;
  for (double v : series.u) var += (v - mean) * (v - mean);
  const double sd = std::sqrt(var / series.u.size());
  if (sd < opt.min_input_std) {
    std::ostringstream os;
    os << "not identifiable: input standard deviation " << sd << " < Options::min_input_std "
       << opt.min_input_std << " (axis not excited)";
    return os.str();
  }
  return {};
}

// The initial state of each segment: the mean of its first (up to) five samples.
template <int NX>
void initial_states(const AxisSeries& series, const std::vector<Segment>& segs, AxisFit<NX>& fit) {
  fit.x0.resize(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::size_t n0 = std::min<std::size_t>(5, segs[i].len), b = segs[i].begin;
    double y0 = 0.0, yd0 = 0.0;
    for (std::size_t k = b; k < b + n0; ++k) {
      y0 += series.y[k] / n0;
      if (NX == 2) yd0 += series.y_dot[k] / n0;
    }
    fit.x0[i][0] = y0;
    if constexpr (NX == 2) fit.x0[i][1] = yd0;
  }
}

// Plain (non-robust) residuals of all segments at the fit.
template <int NX>
std::vector<double> residuals_all(const AxisSeries& series, const std::vector<Segment>& segs,
                                  int axis, double dt, const AxisFit<NX>& f) {
  std::vector<double> r(series.y.size(), 0.0);
  std::vector<double> out;
  out.reserve(series.y.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    SegmentCost<NX>::plain_residuals(series, segs[i], axis, dt, f.log_theta.data(),
                                     f.x0[i].data(), r.data());
    out.insert(out.end(), r.begin(), r.begin() + segs[i].len);
  }
  return out;
}

// RMS of the fitted output over the segments (n samples).
double output_rms(const AxisSeries& series, const std::vector<Segment>& segs, std::size_t n) {
  double y_scale = 0.0;
  for (const auto& s : segs)
    for (std::size_t k = s.begin; k < s.begin + s.len; ++k) y_scale += series.y[k] * series.y[k];
  return std::sqrt(y_scale / n);
}

// Robust noise scale (MAD); noise-free data would otherwise give delta ~ 0 and a pure L1
// objective, hence the floor.
double robust_sigma(const std::vector<double>& res, double y_scale) {
  const double med = median(res);
  std::vector<double> dev(res.size());
  for (std::size_t i = 0; i < res.size(); ++i) dev[i] = std::abs(res[i] - med);
  return std::max(1.4826 * median(dev), 1e-12 * y_scale + 1e-300);
}

// NRMSE of the plain residuals r against the output's variance about its mean.
double nrmse(const AxisSeries& series, const std::vector<Segment>& segs,
             const std::vector<double>& r) {
  double ss = 0.0, mean = 0.0, sv = 0.0;
  std::size_t n = 0;
  for (const auto& s : segs)
    for (std::size_t k = s.begin; k < s.begin + s.len; ++k, ++n) mean += series.y[k];
  mean /= n;
  for (const auto& s : segs)
    for (std::size_t k = s.begin; k < s.begin + s.len; ++k)
      sv += (series.y[k] - mean) * (series.y[k] - mean);
  for (double v : r) ss += v * v;
  return sv > 0.0 ? std::sqrt(ss / sv) : kNaN;
}

// Stage 1, plain least squares: converges from the biased start without the slow
// L1-like steps Huber takes far from the optimum. Stage 2 refits under Huber with the
// noise scale taken robustly (MAD) from the stage-1 residuals.
// Returns why the axis is not identifiable, or "" (fit solved; iterations and the last
// Huber threshold delta written).
template <int NX>
std::string output_error_fit(const AxisSeries& series, const std::vector<Segment>& segs,
                             int axis, double dt, std::size_t factor, const Options& opt,
                             const Progress& base, AxisFit<NX>& fit, int& iterations_out,
                             double& delta_out) {
  if (factor > 1) {
    AxisSeries coarse;
    std::vector<Segment> coarse_segs;
    decimate(series, segs, factor, coarse, coarse_segs);
    solve<NX>(coarse, coarse_segs, axis, dt * factor, 0.0, opt, base, fit);
  } else {
    solve<NX>(series, segs, axis, dt, 0.0, opt, base, fit);
  }
  if (!fit.summary.IsSolutionUsable())
    return "not identifiable: solver failed (least-squares stage): " + fit.summary.message;
  int iterations = static_cast<int>(fit.summary.iterations.size());
  std::vector<double> r = residuals_all<NX>(series, segs, axis, dt, fit);
  const double y_scale = output_rms(series, segs, r.size());
  double sigma = robust_sigma(r, y_scale);
  double delta = opt.huber_k * sigma;
  // The least-squares residuals overstate the noise when outliers pulled that fit; the
  // scale is re-estimated after each Huber fit until it settles.
  for (int round = 0; round < 3; ++round) {
    solve<NX>(series, segs, axis, dt, delta, opt, base, fit);
    iterations += static_cast<int>(fit.summary.iterations.size());
    if (!fit.summary.IsSolutionUsable())
      return "not identifiable: solver failed (Huber stage): " + fit.summary.message;
    r = residuals_all<NX>(series, segs, axis, dt, fit);
    const double s_new = robust_sigma(r, y_scale);
    if (round == 2 || s_new > 0.8 * sigma) break;
    sigma = s_new;
    delta = opt.huber_k * sigma;
  }
  iterations_out = iterations;
  delta_out = delta;
  return {};
}

template <int NX>
AxisResult fit_axis(Side side, int axis, const AxisSeries& series,
                    const std::vector<Segment>& segs, double dt, const Options& opt,
                    double& boot_seconds) {
  constexpr int P = NX + 1;
  AxisResult res;
  ParameterEstimate* est[3] = {&res.M, &res.D, &res.K};
  auto refuse = [&](const std::string& why) {
    res.identifiable = false;
    res.reason = why;
    for (auto* e : est) *e = {kNaN, kNaN, kNaN, kNaN};
    if (NX == 1) res.K = {};
    res.nrmse = kNaN;
    return res;
  };

  if (const std::string why = excitation_problem(series, opt); !why.empty()) return refuse(why);
  AxisFit<NX> fit;
  const auto factor = static_cast<std::size_t>(std::max<long long>(1, std::llround(0.004 / dt)));
  const auto start = equation_error_start<NX>(series, segs, dt, dt * factor);
  for (int i = 0; i < P; ++i) fit.log_theta[i] = std::log(start[i]);
  if (opt.equation_error_only) {
    for (int i = 0; i < P; ++i) *est[i] = {start[i], kNaN, kNaN, kNaN};
    res.nrmse = kNaN;
    res.identifiable = true;
    res.reason = "equation error only (diagnostic, no uncertainty)";
    return res;
  }
  initial_states<NX>(series, segs, fit);
  Progress base;
  base.side = side;
  base.axis = axis;
  double delta = 0.0;
  if (const std::string why = output_error_fit<NX>(series, segs, axis, dt, factor, opt, base, fit,
                                                   res.iterations, delta);
      !why.empty())
    return refuse(why);
  const std::vector<double> r = residuals_all<NX>(series, segs, axis, dt, fit);
  res.nrmse = nrmse(series, segs, r);

  // Per-segment information H_i and gradient g_i of the log parameters at the solution, with
  // the segment's own initial state eliminated (Schur complement).
  std::vector<SegmentFactor<P>> factors;
  if (!segment_factors<NX>(series, segs, axis, dt, delta, fit, factors))
    return refuse("not identifiable: Jacobian evaluation failed at the solution");
  double sd_log[P];
  if (const std::string why = covariance_intervals<NX>(factors, r.size(), segs.size(), fit, opt,
                                                       est, sd_log);
      !why.empty())
    return refuse(why);
  if (opt.bootstrap_samples > 0) {
    const auto tb = std::chrono::steady_clock::now();
    const std::string why =
        bootstrap_intervals<NX>(factors, segs.size(), fit, opt, side, axis, sd_log, est);
    boot_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
    if (!why.empty()) return refuse(why);
  }
  res.identifiable = true;
  return res;
}

}  // namespace

template <int NX>
IdentificationResult fit_axes(Side side, const std::vector<AxisSeries>& axes,
                              const std::vector<Segment>& segs, double dt, const Options& opt) {
  IdentificationResult out;
  out.side = side;
  out.bootstrap_used = opt.bootstrap_samples > 0;
  // Axes are independent problems: with several threads each worker takes whole axes, and
  // the user's callback is serialised so it need not be thread-safe.
  const int workers = std::clamp(opt.num_threads, 1, 6);
  std::mutex progress_mutex;
  Options wopt = opt;
  wopt.num_threads = 1;
  if (opt.progress && workers > 1)
    wopt.progress = [&](const Progress& p) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      opt.progress(p);
    };
  double seconds[6] = {0, 0, 0, 0, 0, 0};
  auto work = [&](int first) {
    for (int i = first; i < 6; i += workers) {
      double boot = 0.0;
      const auto t0 = std::chrono::steady_clock::now();
      out.axes[i] = fit_axis<NX>(side, i, axes[i], segs, dt, wopt, boot);
      seconds[i] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() - boot;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  out.fit_seconds = std::accumulate(seconds, seconds + 6, 0.0);
  return out;
}

template IdentificationResult fit_axes<1>(Side, const std::vector<AxisSeries>&,
                                          const std::vector<Segment>&, double, const Options&);
template IdentificationResult fit_axes<2>(Side, const std::vector<AxisSeries>&,
                                          const std::vector<Segment>&, double, const Options&);

}  // namespace teleop::identify::detail
