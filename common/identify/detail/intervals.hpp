#pragma once
// Internal to teleop::identify: the uncertainty of a fitted axis (covariance from the
// residual variance, then the segment bootstrap), written into its ParameterEstimates.

#include <string>
#include <vector>

#include "identify/detail/model.hpp"

namespace teleop::identify::detail {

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
                     std::vector<SegmentFactor<NX + 1>>& out);

// Estimates and covariance intervals from the summed information of the segments (white-noise
// assumption); sd_log receives the relative standard errors. Returns why the axis is not
// identifiable, or "" (est[0..NX] written).
template <int NX>
std::string covariance_intervals(const std::vector<SegmentFactor<NX + 1>>& factors,
                                 std::size_t n_residuals, std::size_t n_segments,
                                 const AxisFit<NX>& fit, const Options& opt,
                                 ParameterEstimate* const* est, double* sd_log);

// Widens the intervals to the segment bootstrap's spread (never narrower than the covariance
// interval sd_log). Returns why the axis is not identifiable, or "".
template <int NX>
std::string bootstrap_intervals(const std::vector<SegmentFactor<NX + 1>>& factors,
                                std::size_t n_segments, const AxisFit<NX>& fit,
                                const Options& opt, Side side, int axis, const double* sd_log,
                                ParameterEstimate* const* est);

}  // namespace teleop::identify::detail
