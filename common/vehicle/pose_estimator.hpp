#pragma once
// The flight controller's state estimate: IMU propagation at the loop rate (gyro integrates
// the attitude, the accelerometer's specific force plus gravity the velocity) corrected by a
// delayed pose measurement (motion capture, e.g. 100 Hz, some ms old). A complementary /
// alpha-beta filter with latency compensation: the innovation is taken against the estimate
// of the time the pose was measured (a ring of past estimates), and the correction is applied
// to the present estimate and to the stored past ones. Pure and allocation-free.

#include <array>
#include <cstdint>

#include "math/lie.hpp"

namespace teleop::vehicle {

struct PoseEstimatorParams {
  double gain_position = 0.25;   // fraction of the position innovation applied per pose [-]
  double gain_velocity = 2.0;    // velocity correction per metre of innovation per pose [1/s]
  double gain_attitude = 0.1;    // fraction of the attitude innovation applied per pose [-]
  math::Vec3 g_W = math::Vec3(0, 0, -9.81);  // gravity in W [m/s^2]
};

struct EstimatedState {
  math::SE3 X_WS;                    // [m]
  math::Vec3 v_W = math::Vec3::Zero();  // [m/s] in W
  math::Vec3 w_S = math::Vec3::Zero();  // the last gyro reading [rad/s] in S
};

class PoseEstimator {
 public:
  static constexpr int kHistory = 128;  // past estimates kept: latency up to kHistory - 1 steps

  explicit PoseEstimator(const PoseEstimatorParams& p = {}) : p_(p) {}

  void reset(const EstimatedState& s);
  // One IMU step of dt [s]: gyro_S [rad/s] and specific force f_S [m/s^2], both in S.
  void propagate(double dt, const math::Vec3& gyro_S, const math::Vec3& f_S);
  // A pose measured `age_steps` propagate() calls ago (0: now). An age beyond the history is
  // taken against the oldest stored estimate.
  void correct(const math::SE3& X_WS_measured, int age_steps);

  const EstimatedState& state() const { return s_; }

 private:
  struct Past {
    math::Vec3 p;
    math::Mat3 R;
  };
  void apply(const math::Vec3& dp, const math::Vec3& dv, const math::Vec3& dtheta_S);

  PoseEstimatorParams p_;
  EstimatedState s_;
  std::array<Past, kHistory> history_{};
  int head_ = 0;   // index of the newest entry
  int filled_ = 0;
};

}  // namespace teleop::vehicle
