#pragma once
// The vehicle's platform interface: what a flight-controller bridge (state estimate + F/T
// sensor in, wrench or reference command out) implements, and what the simulated OMAV +
// contact world + F/T sensor implement here. Called from the 1 kHz thread: read() first,
// write() last; neither may block, allocate or throw.

#include "control/models.hpp"
#include "math/lie.hpp"

namespace teleop::devices {

using math::SE3;
using math::Vec3;
using math::Wrench;

struct PlatformReading {
  SE3 X_WS;                            // CoM pose in W [m]
  Vec3 v_W = Vec3::Zero();             // CoM velocity in W [m/s]
  Vec3 w_S = Vec3::Zero();             // angular rate in S [rad/s]
  Wrench wrench_ext_S = Wrench::Zero();  // F/T reading moved to the CoM, in S [N; N m]
  bool in_contact = false;             // contact detector (|f| above a threshold on hardware)
  bool ok = true;
};

// Everything a bridge could forward: a wrench command, or the reference for an onboard
// impedance controller.
struct PlatformCommand {
  Wrench u_S = Wrench::Zero();  // control wrench at the CoM in S [N; N m]
  control::TrackingError error;  // eq. (4)-(7) errors, in S
  SE3 X_WSref;                  // reference pose [m]
  Vec3 v_ref_W = Vec3::Zero();  // [m/s] in W
  Vec3 w_ref_S = Vec3::Zero();  // [rad/s] in Sref
};

class VehiclePlatform {
 public:
  virtual ~VehiclePlatform() = default;
  virtual PlatformReading read(double t) = 0;  // t: vehicle steady clock [s]
  virtual void write(double t, const PlatformCommand& command) = 0;
  // Ground truth for telemetry (simulation only): the true tool-tip force in W [N].
  virtual Vec3 true_tip_force_W() const { return Vec3::Zero(); }
};

}  // namespace teleop::devices
