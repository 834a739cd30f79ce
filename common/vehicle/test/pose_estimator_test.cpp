// The flight controller's estimator (vehicle/pose_estimator.hpp): IMU propagation reproduces
// a consistent motion exactly, and delayed pose corrections pull an initial error out without
// the latency biasing the result.

#include "vehicle/pose_estimator.hpp"

#include <gtest/gtest.h>

namespace teleop::vehicle {
namespace {

using math::Vec3;

// Constant acceleration a_W with a level attitude: the accelerometer reads a_W - g_W.
TEST(PoseEstimator, ImuPropagationFollowsAConsistentMotion) {
  PoseEstimator e;
  e.reset({});
  const Vec3 a_W(0.2, -0.1, 0.05);
  for (int i = 0; i < 1000; ++i) e.propagate(0.001, Vec3::Zero(), a_W - Vec3(0, 0, -9.81));
  // Semi-implicit Euler: v = a n dt, p = a dt^2 n (n + 1) / 2.
  EXPECT_LT((e.state().v_W - a_W * 1.0).norm(), 1e-12);
  EXPECT_LT((e.state().X_WS.p - a_W * (1e-6 * 1000 * 1001 / 2)).norm(), 1e-12);
}

// Starting 5 cm and 0.1 rad off, 100 Hz poses 5 ms old: the error decays (the continuous
// equivalent of the gains has poles near -12.5 +- 7.3j rad/s, so 2 s take it below 1e-6).
TEST(PoseEstimator, DelayedPosesRemoveAnInitialError) {
  PoseEstimator e;
  EstimatedState s0;
  s0.X_WS.p = Vec3(0.05, 0, 0);
  s0.X_WS.R = math::exp_so3<double>(Vec3(0, 0, 0.1));
  e.reset(s0);
  math::SE3 truth;
  truth.p = Vec3(0, 0, 1.5);
  int pending_at = -1;
  for (int i = 0; i < 2000; ++i) {
    e.propagate(0.001, Vec3::Zero(), Vec3(0, 0, 9.81));
    if (i % 10 == 0) pending_at = i;
    if (pending_at >= 0 && i == pending_at + 5) e.correct(truth, 5);
  }
  EXPECT_LT((e.state().X_WS.p - truth.p).norm(), 1e-6);
  EXPECT_LT(e.state().v_W.norm(), 1e-5);
  EXPECT_LT(math::log_so3<double>(e.state().X_WS.R).norm(), 1e-6);
}

}  // namespace
}  // namespace teleop::vehicle
