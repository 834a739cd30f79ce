#pragma once
// Synthetic station and vehicle logs for the teleop-identify tests: the simulated devices'
// own models (sim::HapticArm, sim::Omav in ideal-impedance mode) stepped exactly as the
// services step them (read at tick k, command, integrate over the last tick interval in 1 ms
// sub-steps), recorded under the services' channel names. Known parameters, optional loop
// jitter and stalls, an unexcited axis, a hold span, so each input rule can be tested in a
// second instead of a minute-long two-process run.

#include <string>

#include "math/lie.hpp"

namespace teleop::identify_test {

using math::Vec6;

struct StationLogSpec {
  double duration_s = 20.0;
  double rate_hz = 1000.0;
  double jitter_s = 0.0;        // each tick up to this much late (uniform) [s]
  double stall_at_s = -1.0;     // one stall of stall_s at this time (< 0: none)
  double stall_s = 0.2;
  // Peak of the human's multisine wrench per axis [N; N m]; 0 leaves an axis unexcited.
  Vec6 amplitude = (Vec6() << 4, 4, 4, 0.4, 0.4, 0.4).finished();
  Vec6 M_adm = (Vec6() << 10, 10, 10, 1, 1, 1).finished();
  Vec6 D_adm = (Vec6() << 5, 5, 5, 1, 1, 1).finished();
  Vec6 K_rec = (Vec6() << 50, 50, 50, 2, 2, 2).finished();  // rendered recentering feedback
  unsigned seed = 1;
};

struct VehicleLogSpec {
  double duration_s = 20.0;
  double rate_hz = 1000.0;
  double jitter_s = 0.0;
  double hold_from_s = -1.0, hold_to_s = -1.0;  // mode hold in [from, to) (< 0: never)
  Vec6 M_v = (Vec6() << 4.5, 4.5, 4.5, 0.3, 0.3, 0.3).finished();
  Vec6 D_v = (Vec6() << 26.833, 26.833, 26.833, 2.1909, 2.1909, 2.1909).finished();
  Vec6 K_v = (Vec6() << 40, 40, 40, 4, 4, 4).finished();
  double ft_noise_force_N = 0.05, ft_noise_torque_Nm = 0.005;
  bool moving_reference = true;  // the reference accelerates (rate control) besides tau_ext
  // true: tau_ext comes from the simulated world instead of a multisine: the tool tip of
  // tests/identify/identification_ci.yaml (bent rod) against its wall with friction, read by
  // sim::FtSensor at the CoM (what teleop-vehicle logs). The reference then slides and presses
  // the tip along the wall.
  bool wall_contact = false;
  unsigned seed = 2;
};

// Both throw std::runtime_error if the file cannot be written.
void write_station_log(const std::string& path, const StationLogSpec& spec);
void write_vehicle_log(const std::string& path, const VehicleLogSpec& spec);

}  // namespace teleop::identify_test
