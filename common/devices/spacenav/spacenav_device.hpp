#pragma once
// The SpaceMouse backend (`haptic.backend: spacenav`): a 3Dconnexion 6-DoF handle read through
// libspnav from the spacenavd daemon. A SpaceMouse is spring-centred, the input the paper's rate
// control expects: its deflection becomes the handle offset X_MH, two of its buttons arm and
// disarm. It renders no force (DeviceReport::renders_force = false): the station runs
// unilaterally, without interaction feedback.
//
// Threads: a reader thread owns the libspnav connection (poll() on its socket, 5 ms timeout)
// and hands the latest state to the 1 kHz thread through a TripleBuffer; read()/button()/write()
// never block, never allocate and never call libspnav.
//
// ok = false: the daemon closed the connection (spacenavd stopped, device unplugged and the
// daemon gone), latched until restart; or the handle is deflected and no event has arrived for
// `stale_timeout_s` (a deflected SpaceMouse streams events; spacenavd must be configured to
// repeat them, `repeat-interval` in /etc/spnavrc, see docs/devices.md). A resting handle sends
// nothing and is ok.
//
// libspnav keeps one connection per process, so at most one SpacenavDevice exists at a time.
// The socket is libspnav's choice: $SPNAV_SOCKET, else `socket =` in /etc/spnavrc, else
// /var/run/spnav.sock.

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "config/yaml_map.hpp"
#include "devices/haptic_device.hpp"
#include "devices/registry.hpp"
#include "runtime/triple_buffer.hpp"  // header-only; teleop::runtime itself is not linked

namespace teleop::devices {

struct SpacenavConfig {
  double full_scale = 350.0;      // device counts at full deflection (SpaceNavigator: ~350)
  double translation_m = 0.05;    // handle offset at full deflection [m]
  double rotation_rad = 0.3;      // handle rotation at full deflection [rad]
  // For each axis of M (x, y, z, rx, ry, rz): the device axis it reads, 1-based (spacenavd's
  // order x, y, z, rx, ry, rz), negative to invert. Default: spacenavd's axes unchanged.
  std::array<int, 6> axis_map{1, 2, 3, 4, 5, 6};
  int arm_button = 0;             // spacenavd button number that arms
  int disarm_button = 1;          // ... and that disarms
  double stale_timeout_s = 0.1;   // deflected and silent this long -> ok = false [s]
};

// Strict load of `haptic.spacenav` (absent: defaults). Errors name the file and the key.
SpacenavConfig load_spacenav_config(const std::optional<config::Map>& section);

class SpacenavDevice final : public HapticDevice {
 public:
  // Connects to spacenavd; throws DeviceError naming the device, `config_file` and the cause.
  SpacenavDevice(SpacenavConfig config, std::string config_file);
  ~SpacenavDevice() override;
  SpacenavDevice(const SpacenavDevice&) = delete;
  SpacenavDevice& operator=(const SpacenavDevice&) = delete;

  HandleReading read(double t) override;
  void write(double t, const Wrench& tau_fb_M) override;  // nothing to render
  DeviceButton button(double t) override;
  DeviceReport report() const override;

  // The state the reader thread publishes (public for the benchmark and tests).
  struct State {
    std::array<int, 6> axes{};             // spacenavd counts, device order
    std::uint64_t arm_presses = 0;         // press counts since start (buttons are never lost)
    std::uint64_t disarm_presses = 0;
    std::int64_t last_event_ns = 0;        // steady clock of the last event
    bool connected = true;
  };

 private:
  void reader_loop();
  bool deflected(const State& s) const;

  SpacenavConfig config_;
  std::string config_file_;
  runtime::TripleBuffer<State> state_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
  // 1 kHz thread only.
  State latest_;
  std::uint64_t seen_arm_ = 0;
  std::uint64_t seen_disarm_ = 0;
  std::uint64_t faults_ = 0;
  std::atomic<std::uint64_t> events_{0};
};

std::unique_ptr<HapticDevice> make_spacenav(const config::Map& device, const std::optional<config::Map>& own,
                                            const BackendContext& ctx);

}  // namespace teleop::devices
