// The scene builders: frames, quaternion order ([x,y,z,w] in Foxglove), and where the wall,
// the rod and the force arrow end up. Tolerances: 1e-12 for values through one quaternion
// conversion of exact inputs (a few ulp).
#include "foxglove_scene.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace teleop::service::scene {
namespace {

constexpr double kTol = 1e-12;

math::Vec3 rotate(const fg::Quaternion& q, const math::Vec3& v) {
  return math::Quat(q.w, q.x, q.y, q.z) * v;
}
math::Vec3 vec(const fg::Vector3& v) { return {v.x, v.y, v.z}; }

TEST(FoxgloveScene, FrameTransformCarriesFramesTimeAndXyzwQuaternion) {
  math::SE3 X;
  X.R = Eigen::AngleAxisd(M_PI / 2, math::Vec3::UnitZ()).toRotationMatrix();
  X.p = math::Vec3(1, 2, 3);
  const auto t = frame_transform(5'250'000'000LL, "W", "S", X);
  EXPECT_EQ(t.parent_frame_id.view(), "W");
  EXPECT_EQ(t.child_frame_id.view(), "S");
  EXPECT_EQ(t.timestamp.sec, 5u);
  EXPECT_EQ(t.timestamp.nsec, 250'000'000u);
  EXPECT_EQ(vec(t.translation), X.p);
  EXPECT_NEAR(t.rotation.z, std::sqrt(0.5), kTol);
  EXPECT_NEAR(t.rotation.w, std::sqrt(0.5), kTol);
  EXPECT_NEAR(t.rotation.x, 0.0, kTol);
}

TEST(FoxgloveScene, AtMostFourTransformsPerMessage) {
  fg::FrameTransforms tf;
  const auto t = frame_transform(0, "W", "S", math::SE3{});
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(add_transform(tf, t));
  EXPECT_FALSE(add_transform(tf, t));
  EXPECT_EQ(tf.transforms.size, 4u);
}

TEST(FoxgloveScene, WallFaceLiesOnThePlaneFacingTheNormal) {
  const math::Vec3 n = -math::Vec3::UnitX(), point(1.1, 0.3, 0);
  const auto u = wall(0, n, point);
  const auto& e = u.entities.items[0];
  EXPECT_EQ(e.frame_id.view(), "W");
  ASSERT_EQ(e.cubes.size, 1u);
  const auto& c = e.cubes.items[0];
  EXPECT_EQ(vec(c.size), math::Vec3(0.02, 2.0, 2.0));  // unbounded: drawn 2 m x 2 m
  // Centre + half thickness along the cube's x (= the normal) is the point on the face.
  const math::Vec3 face = vec(c.pose.position) + 0.5 * c.size.x * rotate(c.pose.orientation, math::Vec3::UnitX());
  EXPECT_NEAR((face - point).norm(), 0.0, kTol);
  EXPECT_NEAR((rotate(c.pose.orientation, math::Vec3::UnitX()) - n).norm(), 0.0, kTol);
}

TEST(FoxgloveScene, RodRunsFromTheCoMToTheTip) {
  const math::Vec3 tip(0.6, 0, 0);
  const auto u = tool_rod(0, tip);
  const auto& rod = u.entities.items[0].cylinders.items[0];
  const math::Vec3 axis = rotate(rod.pose.orientation, math::Vec3::UnitZ());
  EXPECT_NEAR((vec(rod.pose.position) + 0.5 * rod.size.z * axis - tip).norm(), 0.0, kTol);
  EXPECT_NEAR((vec(rod.pose.position) - 0.5 * rod.size.z * axis).norm(), 0.0, kTol);
}

TEST(FoxgloveScene, ArrowStartsAtTheTipAlongTheForceScaledByLength) {
  const math::Vec3 tip(0.6, 0, 0), f(-3, 4, 0);  // |f| = 5 N
  const auto u = wrench_arrow(0, tip, f, 0.1);
  const auto& a = u.entities.items[0].arrows.items[0];
  EXPECT_EQ(u.entities.items[0].frame_id.view(), "S");
  EXPECT_EQ(vec(a.pose.position), tip);
  EXPECT_NEAR((rotate(a.pose.orientation, math::Vec3::UnitX()) - f / 5.0).norm(), 0.0, kTol);
  EXPECT_NEAR(a.shaft_length, 0.5, kTol);
  const auto zero = wrench_arrow(0, tip, math::Vec3::Zero());
  const auto& none = zero.entities.items[0].arrows.items[0];
  EXPECT_EQ(none.shaft_length, 0.0);
  EXPECT_EQ(none.head_length, 0.0);
}

TEST(FoxgloveScene, ThrustArrowStartsAtTheArmAlongTheThrust) {
  const math::Vec3 arm(0.26, 0.15, 0), f(0, -1.0, 7.4);  // a tilted arm
  const auto u = thrust_arrow(0, "rotor0", arm, f, 0.01);
  const auto& e = u.entities.items[0];
  EXPECT_EQ(e.id.view(), "rotor0");
  EXPECT_EQ(e.frame_id.view(), "S");
  EXPECT_EQ(vec(e.arrows.items[0].pose.position), arm);
  EXPECT_NEAR((rotate(e.arrows.items[0].pose.orientation, math::Vec3::UnitX()) - f.normalized()).norm(), 0.0, kTol);
  EXPECT_NEAR(e.arrows.items[0].shaft_length, 0.01 * f.norm(), kTol);
}

// A structure's shapes in W: each kind as its primitive, at the shape's pose, full sizes, in
// the shape's colour; a bounded plane keeps its extent, its face on the surface.
TEST(FoxgloveScene, StructureShapesAreDrawnAsTheirPrimitivesInW) {
  using Kind = devices::WorldShape::Kind;
  devices::WorldShape s;
  s.X_WG.R = Eigen::AngleAxisd(M_PI / 2, math::Vec3::UnitX()).toRotationMatrix();  // z_G = -y_W
  s.X_WG.p = math::Vec3(1.1, 0, 1.5);
  s.size_m = math::Vec3(0.2, 0.2, 2.0);
  s.rgba = {0.7, 0.7, 0.75, 1.0};
  s.kind = Kind::kCylinder;
  auto u = structure_shape(0, "structure0", s);
  const auto& e = u.entities.items[0];
  EXPECT_EQ(e.frame_id.view(), "W");
  EXPECT_EQ(e.id.view(), "structure0");
  ASSERT_EQ(e.cylinders.size, 1u);
  const auto& c = e.cylinders.items[0];
  EXPECT_EQ(vec(c.pose.position), s.X_WG.p);
  EXPECT_NEAR((rotate(c.pose.orientation, math::Vec3::UnitZ()) - s.X_WG.R.col(2)).norm(), 0.0, kTol);
  EXPECT_EQ(vec(c.size), s.size_m);
  EXPECT_EQ(c.color.b, 0.75);
  s.kind = Kind::kCapsule;  // its caps add a diameter to the length
  EXPECT_NEAR(structure_shape(0, "c", s).entities.items[0].cylinders.items[0].size.z, 2.2, kTol);
  s.kind = Kind::kBox;
  u = structure_shape(0, "b", s);
  ASSERT_EQ(u.entities.items[0].cubes.size, 1u);
  EXPECT_EQ(vec(u.entities.items[0].cubes.items[0].size), s.size_m);
  EXPECT_EQ(u.entities.items[0].cylinders.size, 0u);
  s.kind = Kind::kSphere;
  u = structure_shape(0, "s", s);
  ASSERT_EQ(u.entities.items[0].spheres.size, 1u);
  EXPECT_EQ(vec(u.entities.items[0].spheres.items[0].pose.position), s.X_WG.p);
  EXPECT_EQ(vec(u.entities.items[0].spheres.items[0].size), s.size_m);
  s.kind = Kind::kPlane;
  s.size_m = math::Vec3(3, 4, 0);
  u = structure_shape(0, "p", s);
  ASSERT_EQ(u.entities.items[0].cubes.size, 1u);
  const auto& p = u.entities.items[0].cubes.items[0];
  const math::Vec3 x = rotate(p.pose.orientation, math::Vec3::UnitX());
  EXPECT_NEAR((x - s.X_WG.R.col(2)).norm(), 0.0, kTol);  // thickness along the normal
  EXPECT_NEAR((vec(p.pose.position) + 0.5 * p.size.x * x - s.X_WG.p).norm(), 0.0, kTol);
  EXPECT_NEAR((rotate(p.pose.orientation, math::Vec3::UnitY()) - s.X_WG.R.col(1)).norm(), 0.0, kTol);
  EXPECT_EQ(p.size.y, 4.0);
  EXPECT_EQ(p.size.z, 3.0);
}

}  // namespace
}  // namespace teleop::service::scene
