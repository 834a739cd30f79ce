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

}  // namespace
}  // namespace teleop::service::scene
