#pragma once
// Between the ABI's plain arrays (position [m], quaternion w, x, y, z) and math::SE3; shared by
// both plugin adapters.

#include <cmath>

#include "math/lie.hpp"

namespace teleop::devices {

// False (and `X` left at identity) if a value is not finite or the quaternion is not unit
// within 1e-3 (the validator's tolerance for received quaternions, safety/validation.hpp).
inline bool to_pose(const double p[3], const double q[4], math::SE3& X) {
  const math::Vec3 position(p[0], p[1], p[2]);
  const math::Quat quaternion(q[0], q[1], q[2], q[3]);
  if (!position.allFinite() || !quaternion.coeffs().allFinite() || std::abs(quaternion.norm() - 1.0) > 1e-3) {
    return false;
  }
  X.p = position;
  X.R = quaternion.normalized().toRotationMatrix();
  return true;
}

inline void from_pose(const math::SE3& X, double p[3], double q[4]) {
  const math::Quat quaternion(X.R);
  for (int i = 0; i < 3; ++i) p[i] = X.p[i];
  q[0] = quaternion.w();
  q[1] = quaternion.x();
  q[2] = quaternion.y();
  q[3] = quaternion.z();
}

inline math::Vec6 to_vec6(const double v[6]) { return Eigen::Map<const math::Vec6>(v); }

}  // namespace teleop::devices
