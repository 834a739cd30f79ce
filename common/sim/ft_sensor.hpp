#pragma once
// Simulated 6-axis force/torque sensor mounted between the vehicle and the contact rod. It
// reads the tip force transported to its own origin (frame F, axes aligned with S, origin at
// r_SF_S), adds a constant bias and white Gaussian noise, and the reading is then moved to
// the CoM as in eq. (12) -- what the vehicle service sends back as interaction feedback.

#include <cstdint>
#include <random>

#include "sim/contact.hpp"

namespace teleop::sim {

struct FtSensorParams {
  double noise_force_N = 0.05;    // std dev per sample and axis [N]
  double noise_torque_Nm = 0.005; // std dev per sample and axis, at the sensor [N m]
  Vec6 bias = Vec6::Zero();       // constant offset in F [N; N m]
  std::uint64_t seed = 1;
};

class FtSensor {
 public:
  FtSensor(FtSensorParams params, ToolParams tool);

  // Raw reading in F (at the sensor origin, axes of S) [N; N m]. Draws noise.
  Wrench measure_at_sensor_F(const ContactResult& c);
  // The reading moved to the CoM, in S [N; N m] (eq. 12 with r_SF). Draws noise.
  Wrench measure_at_com_S(const ContactResult& c);

 private:
  FtSensorParams params_;
  ToolParams tool_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace teleop::sim
