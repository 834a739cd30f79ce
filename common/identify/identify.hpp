#pragma once
// Offline identification of the rendered dynamics from logged time series:
//   haptic side, eq. (2):  M_adm dV + D_adm V = tau_H + tau_fb      (per axis: m dv + d v = u)
//   vehicle side, eq. (3): M_v de_v + D_v e_v + K_v e_p = tau_ext   (per axis, de_p = e_v)
// All matrices are diagonal; the 6 axes are [linear; angular] and are identified separately.
//
// Method (why, in short): equation error on finite-difference accelerations is badly biased
// by noise on the differentiated signal (measured here: mass ~45 % low at 30 dB), so it only
// seeds the fit. The estimate is an output-error fit in Ceres: the model is simulated from the
// logged input over segments of a few seconds, each segment with its own free initial state,
// and the logged output (velocity for eq. 2, pose error for eq. 3) is fitted under a Huber
// loss. Parameters are log-parametrised so they stay positive. The simulation steps the same
// discrete law the devices render at the log rate (backward Euler for the admittance device,
// semi-implicit Euler for the vehicle's plant), with each input held over its sample
// interval: a continuous-time model fitted to such data is biased by O(h) (M_adm + D_adm h/2).
// Standard errors come from the residual variance; because that is overconfident when the
// logged input is noisy, a (linearised) segment bootstrap gives the 95 % interval.
//
// This is the only library of the project that links Ceres.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "math/lie.hpp"

namespace teleop::identify {

using math::Vec6;

// Logged haptic-device series, one sample every dt. States are the values at sample k;
// inputs are the values acting over the interval from sample k to k+1 (the last is unused).
// The device law fitted: M_adm (V[k+1] - V[k]) / dt + D_adm V[k+1] = tau_H[k] + tau_fb[k].
struct AdmittanceData {
  double dt = 0.0;                 // sample period [s] (nominal, when `h` is given)
  // Optional: the real step of each interval k -> k+1 [s] (the logged tick intervals of a
  // jittering loop); empty = dt each. The fit then steps each interval as the device did:
  // in sub-steps of at most Options::device_substep_s with the interval's input held.
  std::vector<double> h;
  std::vector<Vec6> V_H;           // handle twist [v; w] in H [m/s; rad/s] (the fitted output)
  std::vector<Vec6> tau_H;         // human wrench on the handle over each interval, in H [N; N m]
  std::vector<Vec6> tau_fb;        // rendered feedback wrench over each interval, in H [N; N m]
  // Indices where a new continuous recording starts (0 implied). Segments never cross one,
  // so several logs can be concatenated.
  std::vector<std::size_t> breaks;
};

// Logged vehicle series, one sample every dt; inputs (tau_ext and the offsets) act over the
// interval from sample k to k+1. The plant law fitted (per axis, h = dt):
//   e_v[k+1] = e_v[k] + h ((tau_ext - D e_v - K e_p)[k] / M - c[k]),
//   e_p[k+1] = e_p[k] + h (e_v[k+1] - b[k]).
struct ImpedanceData {
  double dt = 0.0;                 // sample period [s]
  std::vector<Vec6> e_pose;        // [e_p; e_R] of eq. (4),(5) in S [m; rad] (the fitted output)
  std::vector<Vec6> e_twist;       // [e_v; e_w] of eq. (6),(7) in S [m/s; rad/s]
  std::vector<Vec6> tau_ext;       // external wrench at the CoM in S over each interval [N; N m]
  std::vector<std::size_t> breaks; // as in AdmittanceData
  // Optional known kinematic offsets (empty = zero). Eq. (3) holds with the vehicle's own
  // accelerations [a; alpha] in S, which differ from the error's rate when the reference
  // accelerates or the body rotates; per interval
  // c = [a; alpha] - (e_twist[k+1] - e_twist[k]) / h (mostly the reference's acceleration
  // seen in S) [m/s^2; rad/s^2] and b = e_twist[k+1] - (e_pose[k+1] - e_pose[k]) / h
  // (mostly w x e_p) [m/s; rad/s].
  // Without c, a reference that accelerates is an unmodelled input and biases the fit.
  std::vector<Vec6> pose_rate_offset;   // b
  std::vector<Vec6> twist_rate_offset;  // c
};

enum class Side { kAdmittance, kImpedance };

// One iteration report, for a terminal progress indication.
struct Progress {
  Side side = Side::kAdmittance;
  int axis = 0;          // 0..5
  int iteration = 0;     // Ceres iteration of the current solve
  double cost = 0.0;     // Ceres cost (1/2 sum of squared, Huber-transformed residuals)
};

struct Options {
  double segment_seconds = 3.0;   // length of one simulated segment [s]
  int min_segments = 2;           // a series shorter than this many segments is rejected
  double huber_k = 1.345;         // Huber threshold in units of the robust noise sigma
  int max_iterations = 100;
  int num_threads = 1;             // > 1: axes are fitted in parallel worker threads
  // Excitation checks. An axis whose input standard deviation is below min_input_std (in
  // the input's unit) is not fitted; a fitted axis whose parameter has a relative standard
  // error above max_relative_std_error is "not identifiable" (too little Fisher information).
  double min_input_std = 1e-9;
  double max_relative_std_error = 0.2;
  // Segment bootstrap: replicates resample whole segments with replacement and take one
  // Gauss-Newton step from the full fit (linearised; microseconds per replicate). The 95 %
  // interval is log-normal with the bootstrap spread (corrected for the number of segments)
  // and a Student t quantile for n - 1 segments, never narrower than the covariance interval.
  // 0 disables it; the interval then comes from the covariance alone.
  int bootstrap_samples = 400;
  // Longest single step the haptic device integrates (the simulated one: 1 ms; a late tick
  // is split into such sub-steps plus a remainder); used with AdmittanceData::h. 0 = one
  // step per interval.
  double device_substep_s = 0.001;
  unsigned bootstrap_seed = 1;
  // May be empty. Called once per Ceres iteration; never concurrently (serialised when
  // num_threads > 1).
  std::function<void(const Progress&)> progress;
  // Diagnostic only: report the equation-error start (finite-difference accelerations,
  // despiked, Huber IRLS) instead of the output-error fit, to show its noise bias. No
  // uncertainty is reported then (std_error and interval are NaN).
  bool equation_error_only = false;
};

struct ParameterEstimate {
  double value = 0.0;       // SI: kg, kg m^2, N s/m, N m s/rad, N/m, N m/rad
  double std_error = 0.0;   // covariance-based, scaled by the residual variance
  double ci95_low = 0.0;    // 95 % interval (bootstrap, see Options::bootstrap_samples)
  double ci95_high = 0.0;
};

struct AxisResult {
  ParameterEstimate M, D, K;  // K only for the impedance side
  double nrmse = 0.0;         // ||y - y_sim|| / ||y - mean(y)|| on the fitted output
  bool identifiable = false;
  std::string reason;         // why not, when !identifiable
  int iterations = 0;         // Ceres iterations of the main fit
};

struct IdentificationResult {
  Side side = Side::kAdmittance;
  AxisResult axes[6];
  bool bootstrap_used = false;
  double fit_seconds = 0.0;   // sum over axes of the fit time, bootstrap excluded [s]
  bool all_identifiable() const;
  std::string summary() const;  // human-readable table
};

// Both throw std::invalid_argument naming the field, index and rule when the data are
// unusable (sizes differ, dt <= 0, non-finite sample, series too short).
IdentificationResult identify_admittance(const AdmittanceData& data, const Options& options = {});
IdentificationResult identify_impedance(const ImpedanceData& data, const Options& options = {});

// YAML whose keys match the service configs:
//   admittance -> haptic: {admittance: {M: [6], D: [6]}}
//   impedance  -> vehicle: {impedance: {M: [6], D: [6], K: [6]}}
// Throws std::runtime_error naming the axes when some axis is not identifiable, unless a
// fallback result for those axes is wanted: then pass allow_fallback with fallback values
// (diagonals, [linear; angular]) that are written for those axes, marked in a comment.
struct YamlFallback {
  Vec6 M = Vec6::Zero(), D = Vec6::Zero(), K = Vec6::Zero();
};
std::string to_yaml(const IdentificationResult& result, const YamlFallback* fallback = nullptr);
void write_yaml(const IdentificationResult& result, const std::string& path,
                const YamlFallback* fallback = nullptr);

}  // namespace teleop::identify
