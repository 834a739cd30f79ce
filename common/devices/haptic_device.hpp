#pragma once
// The station's device interface: what a real haptic driver (e.g. a Franka arm running an
// admittance filter with a handle F/T sensor, or a 6-DoF desktop device) implements, and
// what the simulated operator + haptic arm implement here. Called from the 1 kHz thread:
// read() first in a cycle, write() last; neither may block, allocate or throw.

#include <cstdint>

#include "math/lie.hpp"

namespace teleop::devices {

using math::SE3;
using math::Twist;
using math::Wrench;

struct HandleReading {
  SE3 X_MH;                        // handle pose in its idle frame M [m]
  Twist V_H = Twist::Zero();       // handle twist relative to M, in H [m/s; rad/s]
  Wrench tau_H = Wrench::Zero();   // human wrench on the handle, in H [N; N m]
  Wrench tau_H_act = Wrench::Zero();  // simulated operator's active wrench (0 on hardware)
  bool ok = true;                  // false: the device reports a fault (no reference is sent)
};

// Buttons a real device has; the simulated one presses them from its scenario/config.
enum class DeviceButton : std::uint8_t { kNone = 0, kArm, kDisarm };

class HapticDevice {
 public:
  virtual ~HapticDevice() = default;
  // t: station steady clock [s].
  virtual HandleReading read(double t) = 0;
  // The wrench to render on the handle in M [N; N m] until the next write.
  virtual void write(double t, const Wrench& tau_fb_M) = 0;
  virtual DeviceButton button(double t) = 0;
  // Intended motion axis of the operator now (-1 unknown), for telemetry.
  virtual int intended_axis(double /*t*/) const { return -1; }
};

}  // namespace teleop::devices
