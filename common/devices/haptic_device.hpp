#pragma once
// The station's device interface: what a real haptic driver (e.g. a Franka arm running an
// admittance filter with a handle F/T sensor, a 6-DoF desktop device, a SpaceMouse) implements,
// and what the simulated operator + haptic arm implement. Backends are chosen by config
// (`haptic.backend`, devices/registry.hpp). Called from the 1 kHz thread only, in this order
// every cycle: read(), button(), [core step], write(), on_armed(); none may block, allocate or
// throw.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "math/lie.hpp"

namespace teleop::devices {

using math::SE3;
using math::Twist;
using math::Wrench;

struct HandleReading {
  SE3 X_MH;                        // handle pose in its idle frame M [m]
  Twist V_H = Twist::Zero();       // handle twist relative to M, in H [m/s; rad/s]
  Wrench tau_H = Wrench::Zero();   // human wrench on the handle, in H [N; N m] (0 if not sensed)
  Wrench tau_H_act = Wrench::Zero();  // simulated operator's active wrench, in H (0 on hardware)
  // false: the device reports a fault or is silent; the station then sends hold references
  // and renders nothing until readings are ok again and the operator re-arms.
  bool ok = true;
};

// Buttons a real device has; the simulated one presses them from its scenario/config.
enum class DeviceButton : std::uint8_t { kNone = 0, kArm, kDisarm };

// What a backend reports at exit (and at start: `renders_force`): typed figures the station
// puts in its exit summary, e.g. {"read_us_p99.9", 3.1}.
struct DeviceReport {
  std::string backend;        // "simulated", "spacenav", "plugin:<file>"
  bool renders_force = true;  // false: unilateral device (no interaction feedback rendered)
  std::vector<std::pair<std::string, double>> figures;
  std::uint64_t faults = 0;   // readings with ok = false
};

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  // t: station steady clock [s].
  virtual HandleReading read(double t) = 0;
  // The wrench to render on the handle in M [N; N m] until the next write.
  virtual void write(double t, const Wrench& tau_fb_M) = 0;
  virtual DeviceButton button(double t) = 0;
  // The station's arming state after this cycle's step (a status light; the simulated operator
  // starts its scenario at the first arming).
  virtual void on_armed(double /*t*/, bool /*armed*/) {}
  // True once the device has nothing more to do (a simulated scenario is over). A real device
  // never finishes: the service runs until stopped.
  virtual bool finished(double /*t*/) const { return false; }
  // Intended motion axis of the operator now, for the coupling meter: 0..5, -1 nothing
  // intended (simulated operators know it), -2 not known (the meter detects the dominant axis).
  virtual int intended_axis(double /*t*/) const { return -2; }
  virtual DeviceReport report() const = 0;
};

}  // namespace teleop::devices
