#include "vehicle/tiltrotor_allocation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teleop::vehicle {

using Vec12 = Eigen::Matrix<double, 2 * kTiltArms, 1>;

TiltrotorGeometry omav_geometry() {
  TiltrotorGeometry g;
  for (int k = 0; k < kTiltArms; ++k) g.arm_azimuth_rad[k] = (30.0 + 60.0 * k) * M_PI / 180.0;
  // Coaxial counter-rotating pair, upper 0.015 m, lower 0.005 m (RotorS omav.xacro); arms
  // alternate their spin: net (0.015 - 0.005) / 2 per newton of the pair's thrust.
  for (int k = 0; k < kTiltArms; ++k) g.drag_m[k] = (k % 2 == 0 ? 1.0 : -1.0) * 0.005;
  return g;
}

TiltrotorAllocation::TiltrotorAllocation(const TiltrotorGeometry& g) : g_(g) {
  if (!(g.arm_length_m > 0) || !(g.thrust_max_N > 0) || !(g.mass_kg > 0))
    throw std::invalid_argument("TiltrotorGeometry: arm_length_m, thrust_max_N and mass_kg must be > 0");
  for (int k = 0; k < kTiltArms; ++k) {
    const double a = g.arm_azimuth_rad[k];
    const math::Vec3 r = g.arm_length_m * math::Vec3(std::cos(a), std::sin(a), 0.0);
    const math::Vec3 e_t(-std::sin(a), std::cos(a), 0.0);
    const math::Vec3 e_z = math::Vec3::UnitZ();
    A_.col(2 * k) << e_t, r.cross(e_t) + g.drag_m[k] * e_t;
    A_.col(2 * k + 1) << e_z, r.cross(e_z) + g.drag_m[k] * e_z;
  }
  const math::Mat6 AAt = A_ * A_.transpose();
  const Eigen::LLT<math::Mat6> llt(AAt);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("TiltrotorGeometry: allocation matrix is rank deficient");
  A_pinv_ = A_.transpose() * llt.solve(math::Mat6::Identity());
}

double TiltrotorAllocation::scale_within_limit(const Vec12& u_g, const Vec12& u_c) const {
  // Largest s in [0, 1] with |g_k + s c_k| <= F_max for every arm k.
  const double F2 = g_.thrust_max_N * g_.thrust_max_N;
  double s = 1.0;
  for (int k = 0; k < kTiltArms; ++k) {
    const Eigen::Vector2d gk = u_g.segment<2>(2 * k), ck = u_c.segment<2>(2 * k);
    if ((gk + ck).squaredNorm() <= F2) continue;
    const double a = ck.squaredNorm(), b = gk.dot(ck), c = gk.squaredNorm() - F2;
    if (c >= 0.0 || a <= 0.0) return 0.0;  // gravity alone is beyond the limit
    s = std::min(s, (-b + std::sqrt(b * b - a * c)) / a);
  }
  return std::clamp(s, 0.0, 1.0);
}

TiltrotorCommand TiltrotorAllocation::allocate(const math::Wrench& u_S, const math::Mat3& R_WS,
                                               const std::array<double, kTiltArms>& last_tilt_rad) const {
  math::Wrench w_g = math::Wrench::Zero();
  w_g.head<3>() = R_WS.transpose() * math::Vec3(0, 0, g_.mass_kg * g_.gravity_mps2);
  const Vec12 u_g = A_pinv_ * w_g;
  const Vec12 u_c = A_pinv_ * u_S;
  const double s = scale_within_limit(u_g, u_c);
  Vec12 u = u_g + s * u_c;
  TiltrotorCommand cmd;
  cmd.saturated = s < 1.0;
  for (int k = 0; k < kTiltArms; ++k) {
    double y = u(2 * k), z = u(2 * k + 1);
    double F = std::hypot(y, z);
    if (F > g_.thrust_max_N) {  // only when gravity alone exceeds it
      y *= g_.thrust_max_N / F;
      z *= g_.thrust_max_N / F;
      F = g_.thrust_max_N;
      cmd.saturated = true;
    }
    u(2 * k) = y;
    u(2 * k + 1) = z;
    cmd.thrust_N[k] = F;
    const double last = last_tilt_rad[k];
    cmd.tilt_rad[k] = F > 1e-9 ? last + std::remainder(std::atan2(-y, z) - last, 2.0 * M_PI) : last;
  }
  cmd.achieved_S = A_ * u - w_g;
  return cmd;
}

math::Wrench TiltrotorAllocation::wrench(const std::array<double, kTiltArms>& tilt_rad,
                                         const std::array<double, kTiltArms>& thrust_N) const {
  Vec12 u;
  for (int k = 0; k < kTiltArms; ++k) {
    u(2 * k) = -thrust_N[k] * std::sin(tilt_rad[k]);
    u(2 * k + 1) = thrust_N[k] * std::cos(tilt_rad[k]);
  }
  return A_ * u;
}

}  // namespace teleop::vehicle
