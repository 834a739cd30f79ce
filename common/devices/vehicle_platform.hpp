#pragma once
// The vehicle's platform interface: what a flight-controller bridge (state estimate + F/T
// sensor in, wrench or reference command out) implements, and what the simulated OMAV +
// contact world + F/T sensor implement. Backends are chosen by config (`platform.backend`,
// devices/registry.hpp). Called from the 1 kHz thread only: read() first, write() last;
// neither may block, allocate or throw.

#include <array>
#include <optional>
#include <vector>

#include "control/models.hpp"
#include "devices/haptic_device.hpp"  // DeviceReport
#include "devices/world_shape.hpp"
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
  bool in_contact = false;             // contact detector (|f| above a threshold)
  // false: the state estimate or the F/T sensor is faulty; the vehicle core holds.
  bool ok = true;
};

// Everything a bridge could forward: a wrench command, or the reference for an onboard
// impedance controller.
struct PlatformCommand {
  Wrench u_S = Wrench::Zero();  // control wrench at the CoM in S [N; N m]
  control::TrackingError error;  // eq. (4)-(7) errors, in S
  SE3 X_WSref;                  // reference pose [m]
  Vec3 v_ref_W = Vec3::Zero();  // [m/s] in W
  Vec3 w_ref_Sref = Vec3::Zero();  // [rad/s] in Sref
};

// Ground truth a simulator knows and hardware does not (telemetry and test suites only).
struct PlatformTruth {
  bool in_contact = false;
  Wrench wrench_ext_S = Wrench::Zero();  // true contact wrench at the CoM, in S [N; N m]
  Vec3 tip_force_W = Vec3::Zero();           // true force of the wall on the tip, in W [N]
};

// What a viewer can draw of the platform: the tool and the structure's shapes (the analytic
// world's wall is one plane; a MuJoCo structure lists its geoms).
struct PlatformScene {
  Vec3 r_ST_S = Vec3::Zero();  // tool tip from the CoM, in S [m]; a platform sets its own
  std::vector<WorldShape> structure;
};

// What a viewer can draw of the actuators each cycle, if the platform knows them (a
// simulator): one thrust vector per tilt arm (both rotors), at the arm's tilt axis.
struct PlatformActuators {
  static constexpr int kMaxArms = 6;
  int arms = 0;
  std::array<Vec3, kMaxArms> p_S{};       // arm (tilt axis) position from the CoM, in S [m]
  std::array<Vec3, kMaxArms> thrust_S{};  // the arm's thrust, in S [N]
};

class VehiclePlatform {
 public:
  virtual ~VehiclePlatform() = default;
  virtual PlatformReading read(double t) = 0;  // t: vehicle steady clock [s]
  virtual void write(double t, const PlatformCommand& command) = 0;
  virtual std::optional<PlatformTruth> truth() const { return std::nullopt; }
  virtual std::optional<PlatformScene> scene() const { return std::nullopt; }
  virtual std::optional<PlatformActuators> actuators() const { return std::nullopt; }
  virtual DeviceReport report() const = 0;
};

}  // namespace teleop::devices
