#include "sim/ft_sensor.hpp"

#include <stdexcept>

namespace teleop::sim {

FtSensor::FtSensor(FtSensorParams params, ToolParams tool)
    : params_(params), tool_(tool), rng_(params.seed) {
  if (!(params_.noise_force_N >= 0) || !(params_.noise_torque_Nm >= 0)) {
    throw std::invalid_argument("FtSensorParams: noise std devs must be >= 0");
  }
}

Wrench FtSensor::measure_at_sensor_F(const ContactResult& c) {
  // The contact force in S equals the CoM force (the rod is massless); only the lever changes.
  const Vec3 f_S = c.wrench_ext_S.head<3>();
  Wrench reading = wrench_at_com(f_S, tool_.r_ST_S - tool_.r_SF_S) + params_.bias;
  for (int i = 0; i < 6; ++i) {
    const double sigma = i < 3 ? params_.noise_force_N : params_.noise_torque_Nm;
    reading[i] += sigma * normal_(rng_);
  }
  return reading;
}

Wrench FtSensor::measure_at_com_S(const ContactResult& c) {
  const Wrench r_F = measure_at_sensor_F(c);
  Wrench out;
  out << r_F.head<3>(), r_F.tail<3>() + tool_.r_SF_S.cross(r_F.head<3>());
  return out;
}

}  // namespace teleop::sim
