#include "foxglove_scene.hpp"

#include <cmath>

namespace teleop::service::scene {
namespace {

fg::Vector3 vector3(const math::Vec3& v) { return {v.x(), v.y(), v.z()}; }
fg::Quaternion quaternion(const math::Quat& q) {
  const math::Quat n = q.normalized();
  return {n.x(), n.y(), n.z(), n.w()};
}
fg::Pose pose(const math::Vec3& p, const math::Quat& q) { return {vector3(p), quaternion(q)}; }

// One entity in `frame`, timestamped, living until replaced (lifetime 0).
fg::SceneUpdate entity(std::int64_t t_ns, std::string_view frame, std::string_view id) {
  fg::SceneUpdate u;
  fg::SceneEntity* e = u.entities.push();
  e->timestamp = time_of(t_ns);
  e->frame_id.assign(frame);
  e->id.assign(id);
  e->frame_locked = true;
  return u;
}

// Rotation taking unit axis `from` onto the direction of `to` (identity for a zero `to`).
math::Quat align(const math::Vec3& from, const math::Vec3& to) {
  if (to.norm() < 1e-12) return math::Quat::Identity();
  return math::Quat::FromTwoVectors(from, to);
}

}  // namespace

fg::Time time_of(std::int64_t t_ns) {
  const std::int64_t t = t_ns < 0 ? 0 : t_ns;
  return {static_cast<std::uint32_t>(t / 1'000'000'000), static_cast<std::uint32_t>(t % 1'000'000'000)};
}

fg::FrameTransform frame_transform(std::int64_t t_ns, std::string_view parent,
                                   std::string_view child, const math::SE3& X_parent_child) {
  fg::FrameTransform f;
  f.timestamp = time_of(t_ns);
  f.parent_frame_id.assign(parent);
  f.child_frame_id.assign(child);
  f.translation = vector3(X_parent_child.p);
  f.rotation = quaternion(math::Quat(X_parent_child.R));
  return f;
}

bool add_transform(fg::FrameTransforms& out, const fg::FrameTransform& transform) {
  fg::FrameTransform* slot = out.transforms.push();
  if (slot) *slot = transform;
  return slot != nullptr;
}

fg::PoseInFrame pose_in_frame(std::int64_t t_ns, std::string_view frame, const math::SE3& X_frame_body) {
  fg::PoseInFrame p;
  p.timestamp = time_of(t_ns);
  p.frame_id.assign(frame);
  p.pose = pose(X_frame_body.p, math::Quat(X_frame_body.R));
  return p;
}

fg::SceneUpdate structure_shape(std::int64_t t_ns, std::string_view id, const devices::WorldShape& shape) {
  using Kind = devices::WorldShape::Kind;
  constexpr double kPlaneThickness_m = 0.02, kUnboundedSide_m = 2.0;
  fg::SceneUpdate u = entity(t_ns, "W", id);
  fg::SceneEntity& e = u.entities.items[0];
  const fg::Color color{shape.rgba[0], shape.rgba[1], shape.rgba[2], shape.rgba[3]};
  const math::Quat q(shape.X_WG.R);
  const math::Vec3& size = shape.size_m;
  switch (shape.kind) {
    case Kind::kPlane: {
      // The cube's x axis along the normal z_G (its y along y_G), its free face on the surface.
      fg::CubePrimitive* cube = e.cubes.push();
      const math::Quat x_along_z(Eigen::AngleAxisd(-M_PI / 2, math::Vec3::UnitY()));
      cube->pose = pose(shape.X_WG.p - 0.5 * kPlaneThickness_m * shape.X_WG.R.col(2), q * x_along_z);
      cube->size = {kPlaneThickness_m, size.y() > 0 ? size.y() : kUnboundedSide_m,
                    size.x() > 0 ? size.x() : kUnboundedSide_m};
      cube->color = color;
      break;
    }
    case Kind::kBox:
      *e.cubes.push() = {pose(shape.X_WG.p, q), vector3(size), color};
      break;
    case Kind::kCylinder:
    case Kind::kCapsule: {
      fg::CylinderPrimitive* c = e.cylinders.push();  // cylinders run along z, as z_G
      c->pose = pose(shape.X_WG.p, q);
      const double caps = shape.kind == Kind::kCapsule ? size.x() : 0.0;
      c->size = {size.x(), size.y(), size.z() + caps};
      c->color = color;
      break;
    }
    case Kind::kSphere:
      *e.spheres.push() = {pose(shape.X_WG.p, q), vector3(size), color};
      break;
  }
  return u;
}

fg::SceneUpdate wall(std::int64_t t_ns, const math::Vec3& normal_W, const math::Vec3& point_W) {
  return structure_shape(t_ns, "wall", devices::plane_shape(normal_W, point_W));
}

fg::SceneUpdate tool_rod(std::int64_t t_ns, const math::Vec3& r_ST_S) {
  constexpr double kDiameter_m = 0.02;
  fg::SceneUpdate u = entity(t_ns, "S", "tool");
  fg::CylinderPrimitive* rod = u.entities.items[0].cylinders.push();
  rod->pose = pose(0.5 * r_ST_S, align(math::Vec3::UnitZ(), r_ST_S));  // cylinders run along z
  rod->size = {kDiameter_m, kDiameter_m, r_ST_S.norm()};
  rod->color = {0.2, 0.2, 0.2, 1.0};
  return u;
}

fg::SceneUpdate wrench_arrow(std::int64_t t_ns, const math::Vec3& r_ST_S, const math::Vec3& f_S,
                             double m_per_N) {
  fg::SceneUpdate u = entity(t_ns, "S", "contact_force");
  fg::ArrowPrimitive* arrow = u.entities.items[0].arrows.push();
  arrow->pose = pose(r_ST_S, align(math::Vec3::UnitX(), f_S));  // arrows point along x
  arrow->shaft_length = f_S.norm() * m_per_N;
  arrow->shaft_diameter = 0.015;
  arrow->head_length = arrow->shaft_length > 0 ? 0.04 : 0.0;
  arrow->head_diameter = 0.035;
  arrow->color = {0.9, 0.2, 0.1, 1.0};
  return u;
}

fg::SceneUpdate thrust_arrow(std::int64_t t_ns, std::string_view id, const math::Vec3& p_S, const math::Vec3& f_S,
                             double m_per_N) {
  fg::SceneUpdate u = entity(t_ns, "S", id);
  fg::ArrowPrimitive* arrow = u.entities.items[0].arrows.push();
  arrow->pose = pose(p_S, align(math::Vec3::UnitX(), f_S));
  arrow->shaft_length = f_S.norm() * m_per_N;
  arrow->shaft_diameter = 0.01;
  arrow->head_length = arrow->shaft_length > 0 ? 0.02 : 0.0;
  arrow->head_diameter = 0.025;
  arrow->color = {0.1, 0.5, 0.9, 1.0};
  return u;
}

}  // namespace teleop::service::scene
