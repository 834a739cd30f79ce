#pragma once
// Internal to teleop::identify: the output-error fit of all six axes of one side (equation-
// error start, least squares, then Huber), each axis's uncertainty from intervals.hpp.

#include <vector>

#include "identify/detail/model.hpp"

namespace teleop::identify::detail {

// Axes are independent problems, spread over Options::num_threads workers (at most 6).
template <int NX>
IdentificationResult fit_axes(Side side, const std::vector<AxisSeries>& axes,
                              const std::vector<Segment>& segs, double dt, const Options& opt);

}  // namespace teleop::identify::detail
