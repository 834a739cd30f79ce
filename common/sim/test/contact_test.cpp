#include <gtest/gtest.h>

#include <cmath>

#include "sim/contact.hpp"
#include "sim/ft_sensor.hpp"
#include "sim/omav.hpp"

namespace teleop::sim {
namespace {

// Whiteboard facing the vehicle: normal -x_W, surface 1 cm closer than the 0.6 m tool tip.
WallParams whiteboard() {
  WallParams w;
  w.normal_W = -Vec3::UnitX();
  w.point_W = Vec3(0.59, 0.0, 0.0);
  return w;
}

TEST(Contact, PushingIntoTheWallGivesAForceAgainstXS) {
  const WallParams wall = whiteboard();
  const ContactResult c = contact(wall, ToolParams{}, OmavState{});
  ASSERT_TRUE(c.in_contact);
  EXPECT_NEAR(c.penetration_m, 0.01, 1e-12);
  EXPECT_NEAR(c.f_tip_W.x(), -wall.stiffness_N_per_m * 0.01, 1e-9);
  EXPECT_NEAR(c.f_tip_W.tail<2>().norm(), 0.0, 1e-12);
  EXPECT_LT(c.wrench_ext_S[0], 0.0);
  EXPECT_NEAR(c.wrench_ext_S.tail<3>().norm(), 0.0, 1e-12);  // r_ST parallel to f

  // Approaching adds damping force; out of contact nothing.
  OmavState approaching;
  approaching.v_W = Vec3(0.1, 0, 0);
  EXPECT_LT(contact(wall, ToolParams{}, approaching).f_tip_W.x(), c.f_tip_W.x());
  OmavState away;
  away.X_WS.p = Vec3(-0.02, 0, 0);
  const ContactResult free = contact(wall, ToolParams{}, away);
  EXPECT_FALSE(free.in_contact);
  EXPECT_EQ(free.wrench_ext_S, Wrench::Zero());
}

TEST(Contact, NeverPulls) {
  const WallParams wall = whiteboard();
  OmavState leaving;
  leaving.v_W = Vec3(-1.0, 0.0, 0.3);  // k d = 20 N < c v_n = 30 N
  const ContactResult c = contact(wall, ToolParams{}, leaving);
  EXPECT_EQ(c.f_tip_W, Vec3::Zero());
  EXPECT_EQ(c.wrench_ext_S, Wrench::Zero());
  // Over a sweep of states the normal component never points into the wall.
  for (double vx = -2.0; vx <= 2.0; vx += 0.05) {
    for (double d = -0.01; d <= 0.05; d += 0.005) {
      OmavState s;
      s.X_WS.p = Vec3(d, 0, 0);
      s.v_W = Vec3(vx, 0.1, -0.2);
      EXPECT_GE(contact(wall, ToolParams{}, s).f_tip_W.dot(wall.normal_W), 0.0);
    }
  }
}

TEST(Contact, FrictionTorqueAboutYSFlipsWithSlidingDirection) {
  const WallParams wall = whiteboard();
  OmavState up, down;
  up.v_W = Vec3(0, 0, 0.1);
  down.v_W = Vec3(0, 0, -0.1);
  const ContactResult cu = contact(wall, ToolParams{}, up);
  const ContactResult cd = contact(wall, ToolParams{}, down);
  EXPECT_LT(cu.f_tip_W.z(), 0.0);  // friction opposes the slip
  EXPECT_GT(cd.f_tip_W.z(), 0.0);
  // Sliding up: the tip lags, the vehicle feels a positive torque about y_S (paper Fig. 6).
  EXPECT_GT(cu.wrench_ext_S[4], 0.0);
  EXPECT_LT(cd.wrench_ext_S[4], 0.0);
  EXPECT_NEAR(cu.wrench_ext_S[4], -cd.wrench_ext_S[4], 1e-12);
  // Coulomb (regularised) plus viscous, never more.
  const double f_n = wall.stiffness_N_per_m * 0.01;
  EXPECT_LE(std::abs(cu.f_tip_W.z()), wall.mu_coulomb * f_n + wall.viscous_Ns_per_m * 0.1 + 1e-9);
  EXPECT_GT(std::abs(cu.f_tip_W.z()), 0.9 * wall.mu_coulomb * f_n);
}

TEST(Contact, WrenchIsTheTipForceMovedToTheCoM) {
  WallParams wall = whiteboard();
  wall.normal_W = Vec3(-1.0, 0.2, 0.1).normalized();
  wall.point_W = Vec3(0.5, 0.0, 0.0);
  ToolParams tool;
  tool.r_ST_S = Vec3(0.6, 0.05, -0.03);
  OmavState s;
  s.X_WS.R = math::exp_so3<double>(Vec3(0.05, -0.1, 0.4));
  s.X_WS.p = Vec3(0.05, -0.1, 0.02);
  s.v_W = Vec3(0.02, 0.05, 0.1);
  s.w_S = Vec3(0.1, -0.2, 0.05);
  const ContactResult c = contact(wall, tool, s);
  ASSERT_TRUE(c.in_contact);
  ASSERT_GT(c.f_tip_W.norm(), 1.0);
  const Vec3 f_S = s.X_WS.R.transpose() * c.f_tip_W;
  EXPECT_NEAR((c.wrench_ext_S.head<3>() - f_S).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.wrench_ext_S.tail<3>() - tool.r_ST_S.cross(f_S)).norm(), 0.0, 1e-12);
  // The tip kinematics include the rotation of the rod.
  EXPECT_NEAR((c.v_tip_W - (s.v_W + s.X_WS.R * s.w_S.cross(tool.r_ST_S))).norm(), 0.0, 1e-12);
}

TEST(FtSensor, NoiselessReadingAtCoMEqualsContactWrench) {
  ToolParams tool;
  tool.r_ST_S = Vec3(0.6, 0.02, 0.0);
  OmavState s;
  s.v_W = Vec3(0, 0, 0.1);
  const ContactResult c = contact(whiteboard(), tool, s);
  FtSensorParams p;
  p.noise_force_N = 0.0;
  p.noise_torque_Nm = 0.0;
  FtSensor sensor(p, tool);
  EXPECT_NEAR((sensor.measure_at_com_S(c) - c.wrench_ext_S).norm(), 0.0, 1e-12);
  // At the sensor the lever is the rod beyond it only.
  const Wrench at_F = sensor.measure_at_sensor_F(c);
  EXPECT_NEAR((at_F.tail<3>() - (tool.r_ST_S - tool.r_SF_S).cross(c.wrench_ext_S.head<3>())).norm(),
              0.0, 1e-12);

  // A force bias in the sensor shows up at the CoM with its lever r_SF.
  p.bias << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  p.bias[1] = 0.5;
  FtSensor biased(p, tool);
  const Wrench diff = biased.measure_at_com_S(c) - c.wrench_ext_S;
  EXPECT_NEAR((diff.head<3>() - p.bias.head<3>()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((diff.tail<3>() - tool.r_SF_S.cross(Vec3(p.bias.head<3>()))).norm(), 0.0, 1e-12);
}

TEST(FtSensor, NoiseIsSeededAndHasTheConfiguredStdDev) {
  const ContactResult c = contact(whiteboard(), ToolParams{}, OmavState{});
  FtSensorParams p;
  p.noise_force_N = 0.2;
  p.noise_torque_Nm = 0.01;
  p.seed = 5;
  FtSensor a(p, ToolParams{}), b(p, ToolParams{});
  p.seed = 6;
  FtSensor other(p, ToolParams{});
  double sum2 = 0.0;
  const int n = 20000;
  bool differs = false;
  for (int k = 0; k < n; ++k) {
    const Wrench wa = a.measure_at_sensor_F(c);
    ASSERT_EQ(wa, b.measure_at_sensor_F(c));
    differs = differs || wa != other.measure_at_sensor_F(c);
    sum2 += (wa[1] - 0.0) * (wa[1] - 0.0);
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.2, 0.01);
}

}  // namespace
}  // namespace teleop::sim
