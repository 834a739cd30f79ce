#include "identify/identify.hpp"

#include "control/impedance_fields.hpp"
#include "sim/haptic_arm_fields.hpp"

#include <ceres/ceres.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "control/models.hpp"
#include "stats/percentiles.hpp"

namespace teleop::identify {
namespace {

constexpr const char* kAxisNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------
// Data checks and segmentation.

void check_series(const char* fn, const char* field, const std::vector<Vec6>& s, std::size_t n) {
  if (s.size() != n) {
    std::ostringstream os;
    os << fn << ": '" << field << "' has " << s.size() << " samples, expected " << n
       << " (all series must have the same length)";
    throw std::invalid_argument(os.str());
  }
  for (std::size_t k = 0; k < n; ++k)
    for (int i = 0; i < 6; ++i)
      if (!std::isfinite(s[k](i))) {
        std::ostringstream os;
        os << fn << ": '" << field << "'[" << k << "](" << i << ") = " << s[k](i)
           << " is not finite";
        throw std::invalid_argument(os.str());
      }
}

struct Segment {
  std::size_t begin = 0;  // first sample
  std::size_t len = 0;    // number of samples
};

// Splits [0, n) at the breaks into segments of about segment_len samples; a remainder shorter
// than half a segment joins the previous segment so no segment is too short to carry
// information about the dynamics.
std::vector<Segment> make_segments(const char* fn, std::size_t n, double dt,
                                   std::vector<std::size_t> breaks, const Options& opt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) {
    std::ostringstream os;
    os << fn << ": 'dt' = " << dt << " must be > 0";
    throw std::invalid_argument(os.str());
  }
  auto bad_option = [&](const char* name, double value, const char* rule) {
    std::ostringstream os;
    os << fn << ": Options::" << name << " = " << value << " " << rule;
    throw std::invalid_argument(os.str());
  };
  if (opt.min_segments < 1) bad_option("min_segments", opt.min_segments, "must be >= 1");
  if (!(opt.huber_k > 0.0)) bad_option("huber_k", opt.huber_k, "must be > 0 (inf: no Huber)");
  if (opt.max_iterations < 1) bad_option("max_iterations", opt.max_iterations, "must be >= 1");
  if (opt.bootstrap_samples < 0 || opt.bootstrap_samples == 1)
    bad_option("bootstrap_samples", opt.bootstrap_samples, "must be 0 (off) or >= 2");
  if (!(opt.max_relative_std_error > 0.0))
    bad_option("max_relative_std_error", opt.max_relative_std_error, "must be > 0");
  if (!(opt.segment_seconds > 0.0)) {
    std::ostringstream os;
    os << fn << ": Options::segment_seconds = " << opt.segment_seconds << " must be > 0";
    throw std::invalid_argument(os.str());
  }
  const auto seg_len = static_cast<std::size_t>(std::llround(opt.segment_seconds / dt));
  if (seg_len < 8) {
    std::ostringstream os;
    os << fn << ": Options::segment_seconds = " << opt.segment_seconds << " s is only "
       << seg_len << " samples at dt = " << dt << " s; need >= 8";
    throw std::invalid_argument(os.str());
  }
  breaks.push_back(0);
  breaks.push_back(n);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  if (breaks.back() != n) {
    std::ostringstream os;
    os << fn << ": 'breaks' holds index " << breaks.back() << " beyond the " << n << " samples";
    throw std::invalid_argument(os.str());
  }
  std::vector<Segment> segs;
  for (std::size_t b = 0; b + 1 < breaks.size(); ++b) {
    const std::size_t run_begin = breaks[b], run_len = breaks[b + 1] - breaks[b];
    const std::size_t full = run_len / seg_len, rest = run_len % seg_len;
    for (std::size_t s = 0; s < full; ++s) segs.push_back({run_begin + s * seg_len, seg_len});
    if (rest >= seg_len / 2)
      segs.push_back({run_begin + full * seg_len, rest});
    else if (full > 0)
      segs.back().len += rest;
  }
  if (static_cast<int>(segs.size()) < opt.min_segments) {
    std::ostringstream os;
    os << fn << ": series too short: " << n << " samples (" << n * dt << " s at dt = " << dt
       << " s) give " << segs.size() << " segment(s) of " << opt.segment_seconds
       << " s; need at least Options::min_segments = " << opt.min_segments << " ("
       << opt.min_segments * opt.segment_seconds << " s)";
    throw std::invalid_argument(os.str());
  }
  return segs;
}

// ---------------------------------------------------------------------------------------
// One axis, prepared for simulation. Inputs are held over each sample interval: u[k], b[k],
// c[k] act from sample k to k+1, as a device running at the log rate applies them.

struct AxisSeries {
  std::vector<double> y;      // fitted output
  std::vector<double> y_dot;  // derivative of the output state measured directly (impedance)
  std::vector<double> u;      // input over each interval
  // Known kinematic offsets of the impedance model (empty = zero), see ImpedanceData:
  // b enters the pose step, c the twist step.
  std::vector<double> b, c;
  // Per-interval steps [s] (empty = the uniform dt) and the longest single sub-step the
  // device takes within one (0 = one step per interval). Admittance side only.
  std::vector<double> h;
  double max_substep = 0.0;
};

// The inputs of one step: the force-like input u and the kinematic offsets b, c.
constexpr int kInputs = 3;

// One step of the discrete law the devices render at the log rate, through the shared
// model functions of eq. (2) and (3), with the axis's parameters in slot `axis` and inert
// values elsewhere. Fitting the same discretisation the data were produced with is what
// removes the O(h) bias a continuous-time model shows on them (M_adm + D_adm h / 2).
//   NX = 1, x = v, eq. (2) with backward Euler (the admittance device):
//     M (v+ - v) / h + D v+ = u.
//   NX = 2, x = [e_p; e_v], eq. (3) with semi-implicit Euler (the vehicle's plant):
//     e_v+ = e_v + h (a(e_p, e_v, u) - c),   e_p+ = e_p + h (e_v+ - b).
template <int NX, class T>
void device_step(int axis, const T* theta, double h, const T* x, const T* in, T* out) {
  using V6 = math::Vec6T<T>;
  V6 M = V6::Ones(), D = V6::Zero(), u = V6::Zero();
  M(axis) = theta[0];
  D(axis) = theta[1];
  u(axis) = in[0];
  if constexpr (NX == 1) {
    // a(v) = a(0) + v a'(0): the implicit step solved in closed form.
    const V6 zero = V6::Zero();
    V6 one = V6::Zero();
    one(axis) = T(1);
    const T a0 = control::admittance_acceleration<T>(M, D, zero, u, zero)(axis);
    const T slope = control::admittance_acceleration<T>(M, D, one, zero, zero)(axis);
    out[0] = (x[0] + T(h) * a0) / (T(1) - T(h) * slope);
  } else {
    V6 K = V6::Zero(), pose = V6::Zero(), twist = V6::Zero();
    K(axis) = theta[2];
    pose(axis) = x[0];
    twist(axis) = x[1];
    control::TrackingErrorT<T> e;
    e.e_p = pose.template head<3>();
    e.e_R = pose.template tail<3>();
    e.e_v = twist.template head<3>();
    e.e_w = twist.template tail<3>();
    const T a = control::impedance_acceleration<T>(M, D, K, e, u)(axis);
    out[1] = x[1] + T(h) * (a - in[2]);
    out[0] = x[0] + T(h) * (out[1] - in[1]);
  }
}

// The step is linear in (x, inputs): x+ = Phi x + sum over inputs j of g_j in_j. Its
// coefficients are found once per evaluation by stepping basis vectors; the simulation then
// costs one small affine map per sample.
template <int NX, class T>
struct StepMap {
  T Phi[NX][NX];
  T g[kInputs][NX];
};

template <int NX, class T>
StepMap<NX, T> make_step_map(int axis, const T* theta, double h) {
  StepMap<NX, T> m;
  const T zero(0), one(1);
  T x[NX], out[NX], in[kInputs];
  for (int j = 0; j < kInputs; ++j) in[j] = zero;
  for (int j = 0; j < NX; ++j) {
    for (int i = 0; i < NX; ++i) x[i] = (i == j) ? one : zero;
    device_step<NX>(axis, theta, h, x, in, out);
    for (int i = 0; i < NX; ++i) m.Phi[i][j] = out[i];
  }
  for (int i = 0; i < NX; ++i) x[i] = zero;
  for (int c = 0; c < kInputs; ++c) {
    for (int j = 0; j < kInputs; ++j) in[j] = (j == c) ? one : zero;
    device_step<NX>(axis, theta, h, x, in, m.g[c]);
  }
  return m;
}

// Per-sample Huber loss folded into the residual: r~ = sign(r) sqrt(rho(r^2)), so that
// sum r~^2 is the Huber objective. Ceres applies a LossFunction to a whole residual block's
// squared norm, which here would down-weight entire segments instead of single outliers.
template <class T>
T huber_residual(const T& r, double delta) {
  using std::sqrt;
  if (!(delta > 0.0) || !std::isfinite(delta)) return r;
  if (r > T(delta)) return sqrt(T(2.0 * delta) * r - T(delta * delta));
  if (r < T(-delta)) return -sqrt(T(-2.0 * delta) * r - T(delta * delta));
  return r;
}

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

inline double scalar_part(double v) { return v; }
template <class T, int N>
double scalar_part(const ceres::Jet<T, N>& j) {
  return j.a;
}

// Output error of one segment: simulate from the free initial state x0 with the logged
// input, compare with the logged output (the first state component).
template <int NX>
struct SegmentCost {
  static constexpr int kNumParams = NX + 1;
  SegmentCost(const AxisSeries* series, Segment seg, int axis, double dt, double delta)
      : series_(series), seg_(seg), axis_(axis), dt_(dt), delta_(delta) {}

  template <class T>
  bool operator()(const T* log_theta, const T* x0, T* residuals) const {
    using std::exp;
    T theta[kNumParams];
    for (int i = 0; i < kNumParams; ++i) theta[i] = exp(log_theta[i]);
    if constexpr (NX == 1)
      if (!series_->h.empty()) return simulate_ticks(theta, x0, residuals);
    const StepMap<NX, T> m = make_step_map<NX>(axis_, theta, dt_);
    T x[NX], nx[NX];
    for (int i = 0; i < NX; ++i) x[i] = x0[i];
    const double* y = series_->y.data() + seg_.begin;
    const double* u = series_->u.data() + seg_.begin;
    const bool has_b = NX == 2 && !series_->b.empty(), has_c = NX == 2 && !series_->c.empty();
    const double* b = has_b ? series_->b.data() + seg_.begin : nullptr;
    const double* c = has_c ? series_->c.data() + seg_.begin : nullptr;
    for (std::size_t k = 0; k < seg_.len; ++k) {
      residuals[k] = huber_residual(T(y[k]) - x[0], delta_);
      if (k + 1 == seg_.len) break;
      for (int i = 0; i < NX; ++i) {
        T acc = m.g[0][i] * u[k];
        if (has_b) acc += m.g[1][i] * b[k];
        if (has_c) acc += m.g[2][i] * c[k];
        for (int j = 0; j < NX; ++j) acc += m.Phi[i][j] * x[j];
        nx[i] = acc;
      }
      for (int i = 0; i < NX; ++i) x[i] = nx[i];
      // A trial step into unstable parameters must fail cleanly, not fill residuals with inf.
      if ((k & 63) == 0 && !(std::abs(scalar_part(x[0])) < 1e100)) return false;
    }
    return true;
  }

  // Backward Euler over the logged tick intervals (NX = 1): each interval in sub-steps of at
  // most max_substep, the interval's input held, as the device integrates a late tick. The
  // implicit step is affine in v: v+ = (v + s a0) / (1 - s slope), a = a0 + slope v.
  template <class T>
  bool simulate_ticks(const T* theta, const T* x0, T* residuals) const {
    using V6 = math::Vec6T<T>;
    V6 M = V6::Ones(), D = V6::Zero(), unit = V6::Zero(), zero = V6::Zero();
    M(axis_) = theta[0];
    D(axis_) = theta[1];
    unit(axis_) = T(1);
    const T a0_per_u = control::admittance_acceleration<T>(M, D, zero, unit, zero)(axis_);
    const T slope = control::admittance_acceleration<T>(M, D, unit, zero, zero)(axis_);
    const double* y = series_->y.data() + seg_.begin;
    const double* u = series_->u.data() + seg_.begin;
    const double* h = series_->h.data() + seg_.begin;
    const double max_sub = series_->max_substep;
    T v = x0[0];
    for (std::size_t k = 0; k < seg_.len; ++k) {
      residuals[k] = huber_residual(T(y[k]) - v, delta_);
      if (k + 1 == seg_.len) break;
      const T a0 = a0_per_u * u[k];
      for (double left = h[k]; left > 1e-9;) {
        const double sub = max_sub > 0 ? std::min(left, max_sub) : left;
        v = (v + T(sub) * a0) / (T(1) - T(sub) * slope);
        left -= sub;
      }
      if ((k & 63) == 0 && !(std::abs(scalar_part(v)) < 1e100)) return false;
    }
    return true;
  }

  static ceres::CostFunction* Create(const AxisSeries* series, Segment seg, int axis, double dt,
                                     double delta) {
    return new ceres::AutoDiffCostFunction<SegmentCost, ceres::DYNAMIC, kNumParams, NX>(
        new SegmentCost(series, seg, axis, dt, delta), static_cast<int>(seg.len));
  }

  // Plain (non-robust) residuals at given parameters, for the NRMSE and the noise scale.
  static void plain_residuals(const AxisSeries& series, Segment seg, int axis, double dt,
                              const double* log_theta, const double* x0, double* out) {
    SegmentCost c(&series, seg, axis, dt, 0.0);
    c(log_theta, x0, out);
  }

 private:
  const AxisSeries* series_;
  Segment seg_;
  int axis_;
  double dt_;
  double delta_;
};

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
      std::nth_element(w, w + 2, w + 5);
      out[k] = w[2];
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

template <int NX>
struct AxisFit {
  static constexpr int P = NX + 1;
  std::array<double, P> log_theta{};
  std::vector<std::array<double, NX>> x0;
  ceres::Solver::Summary summary;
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

// What one segment contributes to the normal equations of the log parameters at the
// solution, its initial state eliminated: information H and gradient g (J^T r). From the QR
// factor of [J_x0 J_theta r]: H = R_tt^T R_tt, g = R_tt^T z_t.
template <int P>
struct SegmentFactor {
  Eigen::Matrix<double, P, P> H;
  Eigen::Matrix<double, P, 1> g;
};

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

template <int NX>
AxisResult fit_axis(Side side, int axis, const AxisSeries& series,
                    const std::vector<Segment>& segs, double dt, const Options& opt,
                    double& boot_seconds) {
  constexpr int P = NX + 1;
  AxisResult res;
  ParameterEstimate* est[3] = {&res.M, &res.D, &res.K};
  const char* pname[3] = {"M", "D", "K"};
  auto refuse = [&](const std::string& why) {
    res.identifiable = false;
    res.reason = why;
    for (auto* e : est) *e = {kNaN, kNaN, kNaN, kNaN};
    if (NX == 1) res.K = {};
    res.nrmse = kNaN;
    return res;
  };

  // Excitation check before fitting: without input variance there is nothing to identify.
  {
    const double mean = std::accumulate(series.u.begin(), series.u.end(), 0.0) / series.u.size();
    double var = 0.0;
    for (double v : series.u) var += (v - mean) * (v - mean);
    const double sd = std::sqrt(var / series.u.size());
    if (sd < opt.min_input_std) {
      std::ostringstream os;
      os << "not identifiable: input standard deviation " << sd << " < Options::min_input_std "
         << opt.min_input_std << " (axis not excited)";
      return refuse(os.str());
    }
  }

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

  Progress base;
  base.side = side;
  base.axis = axis;
  // Stage 1, plain least squares: converges from the biased start without the slow
  // L1-like steps Huber takes far from the optimum. Stage 2 refits under Huber with the
  // noise scale taken robustly (MAD) from the stage-1 residuals.
  {
    if (factor > 1) {
      AxisSeries coarse;
      std::vector<Segment> coarse_segs;
      decimate(series, segs, factor, coarse, coarse_segs);
      solve<NX>(coarse, coarse_segs, axis, dt * factor, 0.0, opt, base, fit);
    } else {
      solve<NX>(series, segs, axis, dt, 0.0, opt, base, fit);
    }
  }
  if (!fit.summary.IsSolutionUsable())
    return refuse("not identifiable: solver failed (least-squares stage): " +
                  fit.summary.message);
  int iterations = static_cast<int>(fit.summary.iterations.size());

  auto residuals_all = [&](const AxisFit<NX>& f) {
    std::vector<double> r(series.y.size(), 0.0);
    std::vector<double> out;
    out.reserve(series.y.size());
    for (std::size_t i = 0; i < segs.size(); ++i) {
      SegmentCost<NX>::plain_residuals(series, segs[i], axis, dt, f.log_theta.data(),
                                       f.x0[i].data(), r.data());
      out.insert(out.end(), r.begin(), r.begin() + segs[i].len);
    }
    return out;
  };
  std::vector<double> r = residuals_all(fit);
  double y_scale = 0.0;
  for (const auto& s : segs)
    for (std::size_t k = s.begin; k < s.begin + s.len; ++k) y_scale += series.y[k] * series.y[k];
  y_scale = std::sqrt(y_scale / r.size());
  // Robust noise scale (MAD); noise-free data would otherwise give delta ~ 0 and a pure L1
  // objective, hence the floor.
  auto robust_sigma = [&](const std::vector<double>& res) {
    const double med = median(res);
    std::vector<double> dev(res.size());
    for (std::size_t i = 0; i < res.size(); ++i) dev[i] = std::abs(res[i] - med);
    return std::max(1.4826 * median(dev), 1e-12 * y_scale + 1e-300);
  };
  double sigma = robust_sigma(r);
  double delta = opt.huber_k * sigma;
  // The least-squares residuals overstate the noise when outliers pulled that fit; the
  // scale is re-estimated after each Huber fit until it settles.
  for (int round = 0; round < 3; ++round) {
    solve<NX>(series, segs, axis, dt, delta, opt, base, fit);
    iterations += static_cast<int>(fit.summary.iterations.size());
    if (!fit.summary.IsSolutionUsable())
      return refuse("not identifiable: solver failed (Huber stage): " + fit.summary.message);
    r = residuals_all(fit);
    const double s_new = robust_sigma(r);
    if (round == 2 || s_new > 0.8 * sigma) break;
    sigma = s_new;
    delta = opt.huber_k * sigma;
  }
  res.iterations = iterations;
  if (!fit.summary.IsSolutionUsable())
    return refuse("not identifiable: solver failed (Huber stage): " + fit.summary.message);

  // NRMSE on the plain residuals.
  r = residuals_all(fit);
  {
    double ss = 0.0, mean = 0.0, sv = 0.0;
    std::size_t n = 0;
    for (const auto& s : segs)
      for (std::size_t k = s.begin; k < s.begin + s.len; ++k, ++n) mean += series.y[k];
    mean /= n;
    for (const auto& s : segs)
      for (std::size_t k = s.begin; k < s.begin + s.len; ++k)
        sv += (series.y[k] - mean) * (series.y[k] - mean);
    for (double v : r) ss += v * v;
    res.nrmse = sv > 0.0 ? std::sqrt(ss / sv) : kNaN;
  }

  // Per-segment information H_i and gradient g_i of the log parameters at the solution, with
  // the segment's own initial state eliminated (Schur complement).
  std::vector<SegmentFactor<P>> factors;
  if (!segment_factors<NX>(series, segs, axis, dt, delta, fit, factors))
    return refuse("not identifiable: Jacobian evaluation failed at the solution");
  Eigen::Matrix<double, P, P> H = Eigen::Matrix<double, P, P>::Zero();
  for (const auto& f : factors) H += f.H;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, P, P>> eig(H);
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(P - 1)))
    return refuse("not identifiable: Fisher information is singular; the axis is not excited enough");
  const Eigen::Matrix<double, P, P> H_inv = eig.eigenvectors() *
                                            eig.eigenvalues().cwiseInverse().asDiagonal() *
                                            eig.eigenvectors().transpose();
  // Covariance from the residual variance (white-noise assumption).
  const double n_res = static_cast<double>(r.size());
  const double dof = n_res - P - NX * static_cast<double>(segs.size());
  const double s2 = 2.0 * fit.summary.final_cost / std::max(1.0, dof);
  double sd_log[P];
  for (int i = 0; i < P; ++i) sd_log[i] = std::sqrt(std::max(0.0, H_inv(i, i)) * s2);
  for (int i = 0; i < P; ++i) {
    const double v = std::exp(fit.log_theta[i]);
    const double half = student_t975(segs.size() - 1) * sd_log[i];
    *est[i] = {v, v * sd_log[i], v * std::exp(-half), v * std::exp(half)};
  }
  for (int i = 0; i < P; ++i) {
    if (!(sd_log[i] <= opt.max_relative_std_error)) {
      std::ostringstream os;
      os << "not identifiable: Fisher information too small for " << pname[i]
         << ": relative std error " << sd_log[i] << " > Options::max_relative_std_error "
         << opt.max_relative_std_error;
      return refuse(os.str());
    }
  }
  if (opt.bootstrap_samples > 0) {
    const auto tb = std::chrono::steady_clock::now();
    const auto sd_boot = segment_bootstrap<P>(factors, opt, side, axis);
    boot_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - tb).count();
    // Normal interval on the log scale with the bootstrap spread and a Student t quantile
    // for the n segments (the spread is estimated from n clusters), never narrower than the
    // covariance interval.
    for (int i = 0; i < P; ++i) {
      // The bootstrap sees what the covariance misses (input noise): an axis whose spread is
      // that large says nothing, however small its covariance.
      if (!(sd_boot[i] <= opt.max_relative_std_error)) {
        std::ostringstream os;
        os << "not identifiable: bootstrap spread of " << pname[i] << " is " << sd_boot[i]
           << " (relative) > Options::max_relative_std_error " << opt.max_relative_std_error;
        return refuse(os.str());
      }
    }
    for (int i = 0; i < P; ++i) {
      const double half = student_t975(segs.size() - 1) * std::max(sd_boot[i], sd_log[i]);
      const double v = std::exp(fit.log_theta[i]);
      est[i]->ci95_low = v * std::exp(-half);
      est[i]->ci95_high = v * std::exp(half);
    }
  }
  res.identifiable = true;
  return res;
}

template <int NX>
IdentificationResult run(Side side, const std::vector<AxisSeries>& axes,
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

}  // namespace

bool IdentificationResult::all_identifiable() const {
  for (const auto& a : axes)
    if (!a.identifiable) return false;
  return true;
}

std::string IdentificationResult::summary() const {
  std::ostringstream os;
  const bool imp = side == Side::kImpedance;
  os << (imp ? "vehicle impedance (eq. 3)" : "haptic admittance (eq. 2)") << ", 95 % interval from "
     << (bootstrap_used ? "segment bootstrap" : "covariance") << "\n";
  os << std::setprecision(5);
  for (int i = 0; i < 6; ++i) {
    const AxisResult& a = axes[i];
    os << "  " << std::setw(5) << kAxisNames[i] << ": ";
    if (!a.identifiable) {
      os << a.reason << "\n";
      continue;
    }
    auto put = [&](const char* n, const ParameterEstimate& e) {
      os << n << " = " << e.value << " +- " << e.std_error << " [" << e.ci95_low << ", "
         << e.ci95_high << "]  ";
    };
    put("M", a.M);
    put("D", a.D);
    if (imp) put("K", a.K);
    os << "nrmse " << a.nrmse << "\n";
  }
  return os.str();
}

IdentificationResult identify_admittance(const AdmittanceData& data, const Options& options) {
  const char* fn = "identify_admittance";
  const std::size_t n = data.V_H.size();
  check_series(fn, "V_H", data.V_H, n);
  check_series(fn, "tau_H", data.tau_H, n);
  check_series(fn, "tau_fb", data.tau_fb, n);
  if (!data.h.empty() && data.h.size() != n)
    throw std::invalid_argument(std::string(fn) + ": h has " + std::to_string(data.h.size()) + " entries, V_H " +
                                std::to_string(n));
  for (double hk : data.h)
    if (!(hk > 0) || !std::isfinite(hk))
      throw std::invalid_argument(std::string(fn) + ": h holds a step " + std::to_string(hk) + " that is not > 0");
  const auto segs = make_segments(fn, n, data.dt, data.breaks, options);
  std::vector<AxisSeries> axes(6);
  for (int i = 0; i < 6; ++i) {
    axes[i].y.resize(n);
    axes[i].u.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      axes[i].y[k] = data.V_H[k](i);
      axes[i].u[k] = data.tau_H[k](i) + data.tau_fb[k](i);
    }
    axes[i].h = data.h;
    axes[i].max_substep = options.device_substep_s;
  }
  IdentificationResult r = run<1>(Side::kAdmittance, axes, segs, data.dt, options);
  if (data.h.empty() || !(options.device_substep_s > 0)) return r;
  // A tick longer than a device sub-step was integrated in several sub-steps, each with the
  // human wrench of its own instant; the log holds only the last one. How the input was
  // spread inside a tick is therefore not in the data: the fit is repeated with the other
  // extreme placement (one step per tick) and each interval widened by the difference.
  for (auto& a : axes) a.max_substep = 0.0;
  Options quiet = options;
  quiet.progress = nullptr;
  const IdentificationResult one_step = run<1>(Side::kAdmittance, axes, segs, data.dt, quiet);
  for (int i = 0; i < 6; ++i) {
    AxisResult& a = r.axes[i];
    if (!a.identifiable || !one_step.axes[i].identifiable) continue;
    for (auto [e, o] : {std::pair{&a.M, &one_step.axes[i].M}, std::pair{&a.D, &one_step.axes[i].D}}) {
      const double model_error = std::abs(e->value - o->value);
      e->ci95_low -= model_error;
      e->ci95_high += model_error;
    }
  }
  r.fit_seconds += one_step.fit_seconds;
  return r;
}

IdentificationResult identify_impedance(const ImpedanceData& data, const Options& options) {
  const char* fn = "identify_impedance";
  const std::size_t n = data.e_pose.size();
  check_series(fn, "e_pose", data.e_pose, n);
  check_series(fn, "e_twist", data.e_twist, n);
  check_series(fn, "tau_ext", data.tau_ext, n);
  if (!data.pose_rate_offset.empty()) check_series(fn, "pose_rate_offset", data.pose_rate_offset, n);
  if (!data.twist_rate_offset.empty()) check_series(fn, "twist_rate_offset", data.twist_rate_offset, n);
  const auto segs = make_segments(fn, n, data.dt, data.breaks, options);
  std::vector<AxisSeries> axes(6);
  for (int i = 0; i < 6; ++i) {
    axes[i].y.resize(n);
    axes[i].y_dot.resize(n);
    axes[i].u.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      axes[i].y[k] = data.e_pose[k](i);
      axes[i].y_dot[k] = data.e_twist[k](i);
      axes[i].u[k] = data.tau_ext[k](i);
    }
    if (!data.pose_rate_offset.empty()) {
      axes[i].b.resize(n);
      for (std::size_t k = 0; k < n; ++k) axes[i].b[k] = data.pose_rate_offset[k](i);
    }
    if (!data.twist_rate_offset.empty()) {
      axes[i].c.resize(n);
      for (std::size_t k = 0; k < n; ++k) axes[i].c[k] = data.twist_rate_offset[k](i);
    }
  }
  return run<2>(Side::kImpedance, axes, segs, data.dt, options);
}

namespace {

// The identified value of each parameter class (0: M, 1: D, 2: K), fallback for the axes
// that were not identifiable.
Vec6 values_of(const IdentificationResult& result, int which, const YamlFallback* fallback) {
  Vec6 v;
  for (int i = 0; i < 6; ++i) {
    const AxisResult& a = result.axes[i];
    const ParameterEstimate& e = which == 0 ? a.M : which == 1 ? a.D : a.K;
    v(i) = a.identifiable ? e.value : (which == 0 ? fallback->M : which == 1 ? fallback->D : fallback->K)(i);
  }
  return v;
}

// The (key, values) pairs under the section the loader reads them from, from its field list.
std::vector<std::pair<std::string, std::vector<double>>> keyed_values(const IdentificationResult& result,
                                                                      const YamlFallback* fallback) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  config::Collector collect(out);
  if (result.side == Side::kImpedance) {
    control::ImpedanceParams p;
    p.M_v = values_of(result, 0, fallback);
    p.D_v = values_of(result, 1, fallback);
    p.K_v = values_of(result, 2, fallback);
    control::impedance_fields(collect, p);
  } else {
    sim::AdmittanceParams p;
    p.M_adm = values_of(result, 0, fallback);
    p.D_adm = values_of(result, 1, fallback);
    sim::fields(collect, p);
  }
  return out;
}

}  // namespace

std::string to_yaml(const IdentificationResult& result, const YamlFallback* fallback) {
  const bool imp = result.side == Side::kImpedance;
  const char* const* section = imp ? control::kImpedanceSection : sim::kAdmittanceSection;
  std::string missing;
  for (int i = 0; i < 6; ++i)
    if (!result.axes[i].identifiable) missing += std::string(missing.empty() ? "" : ", ") + kAxisNames[i];
  if (!missing.empty() && fallback == nullptr)
    throw std::runtime_error(std::string("to_yaml: refusing to write ") + section[0] + "." + section[1] +
                             ": axes not identifiable: " + missing +
                             " (pass a YamlFallback to write defaults for them)");
  YAML::Emitter em;
  em.SetDoublePrecision(10);
  em << YAML::Comment(std::string("identified offline (teleop_identify, output error); ") +
                      (missing.empty() ? "all axes identified"
                                       : "FALLBACK values for axes: " + missing));
  em << YAML::BeginMap << YAML::Key << section[0] << YAML::Value << YAML::BeginMap << YAML::Key << section[1]
     << YAML::Value << YAML::BeginMap;
  for (const auto& [key, values] : keyed_values(result, fallback))
    em << YAML::Key << key << YAML::Value << YAML::Flow << values;
  em << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  if (!em.good()) throw std::runtime_error("to_yaml: emitter error: " + em.GetLastError());
  return std::string(em.c_str()) + "\n";
}

void write_yaml(const IdentificationResult& result, const std::string& path,
                const YamlFallback* fallback) {
  const std::string text = to_yaml(result, fallback);
  std::ofstream f(path);
  if (!f) throw std::runtime_error("write_yaml: cannot open '" + path + "' for writing");
  f << text;
  if (!f) throw std::runtime_error("write_yaml: write to '" + path + "' failed");
}

}  // namespace teleop::identify
