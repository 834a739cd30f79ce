#pragma once
// Off-axis coupling of the reference velocities while the operator intends one axis (the
// paper's Fig. 4 finding): per intended axis, ratio = mean ||u_off|| / mean |u_on|, with
// u = [v_ref; w_ref] (translation and rotation mixed: both are rates with gain 1/s).

#include <array>
#include <cmath>
#include <cstdint>

#include "math/lie.hpp"

namespace teleop::service {

class CouplingMeter {
 public:
  void add(int intended_axis, const math::Vec6& u) {
    if (intended_axis < 0 || intended_axis > 5) return;
    auto& a = axes_[static_cast<std::size_t>(intended_axis)];
    const double on = std::abs(u[intended_axis]);
    math::Vec6 off = u;
    off[intended_axis] = 0;
    a.on += on;
    a.off += off.norm();
    ++a.n;
  }
  // -1 when the axis was never intended.
  double ratio(int axis) const {
    const auto& a = axes_[static_cast<std::size_t>(axis)];
    return a.n && a.on > 0 ? a.off / a.on : -1.0;
  }
  std::uint64_t samples(int axis) const { return axes_[static_cast<std::size_t>(axis)].n; }

 private:
  struct Axis {
    double on = 0, off = 0;
    std::uint64_t n = 0;
  };
  std::array<Axis, 6> axes_{};
};

}  // namespace teleop::service
