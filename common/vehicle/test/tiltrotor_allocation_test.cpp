// The tiltrotor allocation (vehicle/tiltrotor_allocation.hpp): the commanded arm tilts and
// thrusts render the requested wrench exactly when unsaturated, saturation keeps gravity
// compensation and the direction of the control wrench, and it is reported.

#include "vehicle/tiltrotor_allocation.hpp"

#include <gtest/gtest.h>

#include <random>

namespace teleop::vehicle {
namespace {

using math::Mat3;
using math::Vec3;
using math::Wrench;

Wrench gravity_S(const TiltrotorGeometry& g, const Mat3& R_WS) {
  Wrench w = Wrench::Zero();
  w.head<3>() = R_WS.transpose() * Vec3(0, 0, g.mass_kg * g.gravity_mps2);
  return w;
}

// Without drag the rows of A are orthogonal: A A^T = diag(3, 3, 6, 3 L^2, 3 L^2, 6 L^2)
// for six symmetric arms (the structure the pseudo-inverse relies on).
TEST(TiltrotorAllocation, SymmetricArmsGiveADiagonalGram) {
  TiltrotorGeometry g = omav_geometry();
  g.drag_m.fill(0.0);
  const TiltrotorAllocation a(g);
  const double L2 = g.arm_length_m * g.arm_length_m;
  math::Vec6 d;
  d << 3, 3, 6, 3 * L2, 3 * L2, 6 * L2;
  const math::Mat6 gram = a.A() * a.A().transpose();
  EXPECT_LT((gram - math::Mat6(d.asDiagonal())).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TiltrotorAllocation, HoverIsEqualThrustAndLevelArms) {
  const TiltrotorAllocation a(omav_geometry());
  const TiltrotorCommand c = a.allocate(Wrench::Zero(), Mat3::Identity(), {});
  const double each = a.geometry().mass_kg * a.geometry().gravity_mps2 / kTiltArms;
  for (int k = 0; k < kTiltArms; ++k) {
    EXPECT_NEAR(c.thrust_N[k], each, 1e-9);
    EXPECT_NEAR(c.tilt_rad[k], 0.0, 1e-12);
  }
  EXPECT_FALSE(c.saturated);
}

// Random wrenches within the vehicle's envelope at random attitudes: the tilts and thrusts
// render u + gravity compensation to 1e-9 (double rounding of a 6x12 product is ~1e-14).
TEST(TiltrotorAllocation, RendersTheWrenchExactlyWhenUnsaturated) {
  const TiltrotorAllocation a(omav_geometry());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> f(-15.0, 15.0), tau(-2.0, 2.0), ang(-0.6, 0.6);
  for (int i = 0; i < 1000; ++i) {
    Wrench u;
    u << f(rng), f(rng), f(rng), tau(rng), tau(rng), tau(rng);
    const Mat3 R = math::exp_so3<double>(Vec3(ang(rng), ang(rng), ang(rng)));
    const TiltrotorCommand c = a.allocate(u, R, {});
    ASSERT_FALSE(c.saturated) << "case " << i;
    const Wrench rendered = a.wrench(c.tilt_rad, c.thrust_N) - gravity_S(a.geometry(), R);
    EXPECT_LT((rendered - u).norm(), 1e-9 * std::max(1.0, u.norm())) << "case " << i;
    EXPECT_LT((c.achieved_S - u).norm(), 1e-9 * std::max(1.0, u.norm()));
  }
}

TEST(TiltrotorAllocation, SaturationKeepsGravityAndTheWrenchDirection) {
  TiltrotorGeometry g = omav_geometry();
  const TiltrotorAllocation a(g);
  Wrench u;
  u << 300, 0, 50, 0, 20, 0;  // far beyond 12 rotors of 20.8 N
  const TiltrotorCommand c = a.allocate(u, Mat3::Identity(), {});
  EXPECT_TRUE(c.saturated);
  double max_thrust = 0;
  for (double F : c.thrust_N) max_thrust = std::max(max_thrust, F);
  EXPECT_NEAR(max_thrust, g.thrust_max_N, 1e-9);  // the scale stops at the limit of one arm
  const Wrench rendered = a.wrench(c.tilt_rad, c.thrust_N) - gravity_S(g, Mat3::Identity());
  EXPECT_LT((rendered - c.achieved_S).norm(), 1e-9);
  EXPECT_LT(c.achieved_S.norm(), u.norm());
  EXPECT_NEAR(c.achieved_S.normalized().dot(u.normalized()), 1.0, 1e-12);
}

TEST(TiltrotorAllocation, TiltsAreUnwrappedNearTheLastCommand) {
  const TiltrotorAllocation a(omav_geometry());
  std::array<double, kTiltArms> last{};
  last.fill(2.0 * M_PI);  // the servos went round once
  const TiltrotorCommand c = a.allocate(Wrench::Zero(), Mat3::Identity(), last);
  for (double t : c.tilt_rad) EXPECT_NEAR(t, 2.0 * M_PI, 1e-12);
}

}  // namespace
}  // namespace teleop::vehicle
