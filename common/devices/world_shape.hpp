#pragma once
// The structure a vehicle can touch, as a viewer draws it: primitive shapes with their pose
// in W and their size in m, vendor-free (a MuJoCo structure's geoms, the analytic world's
// wall). Header only: the scene builders (services/common/foxglove_scene.hpp) draw it without
// linking a device backend.

#include <array>
#include <cstdint>

#include "math/lie.hpp"

namespace teleop::devices {

// One primitive shape: its kind, its frame G in W and its size [m]. Plane: the surface
// through G's origin, z_G its outward normal, size x and y its extent along x_G, y_G (0:
// unbounded). Box: the sides along x_G, y_G, z_G. Cylinder and capsule: axis z_G, size x = y
// the diameter, z the length of the cylindrical part (a capsule adds a half sphere at each
// end). Sphere (or ellipsoid): the diameters along x_G, y_G, z_G. Colour RGBA in [0, 1].
struct WorldShape {
  enum class Kind : std::uint8_t { kPlane, kBox, kCylinder, kCapsule, kSphere };
  Kind kind = Kind::kPlane;
  math::SE3 X_WG;
  math::Vec3 size_m = math::Vec3::Zero();
  std::array<double, 4> rgba{0.6, 0.6, 0.65, 0.8};
};

// An unbounded plane through point_W [m] with outward normal normal_W (any length > 0), in W.
inline WorldShape plane_shape(const math::Vec3& normal_W, const math::Vec3& point_W) {
  WorldShape s;
  s.X_WG.R = math::Quat::FromTwoVectors(math::Vec3::UnitZ(), normal_W).toRotationMatrix();
  s.X_WG.p = point_W;
  return s;
}

}  // namespace teleop::devices
