#pragma once
// Internal to teleop::identify (not installed): the per-axis model the fit simulates, its
// output-error cost and the fitted state. Shared by fit.cpp and intervals.cpp.

#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "control/models.hpp"
#include "identify/identify.hpp"

namespace teleop::identify::detail {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kParamNames[3] = {"M", "D", "K"};

struct Segment {
  std::size_t begin = 0;  // first sample
  std::size_t len = 0;    // number of samples
};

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

template <int NX>
struct AxisFit {
  static constexpr int P = NX + 1;
  std::array<double, P> log_theta{};
  std::vector<std::array<double, NX>> x0;
  ceres::Solver::Summary summary;
};

}  // namespace teleop::identify::detail
