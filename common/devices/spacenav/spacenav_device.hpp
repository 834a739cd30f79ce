#pragma once
// The SpaceMouse backend (`haptic.backend: spacenav`): a 3Dconnexion 6-DoF handle read through
// libspnav from the spacenavd daemon. A SpaceMouse is spring-centred, the input the paper's rate
// control expects: its deflection becomes the handle offset X_MH, two of its buttons arm and
// disarm. It renders no force (DeviceReport::renders_force = false): the station runs
// unilaterally, without interaction feedback.
//
// Threads: a reader thread owns the connection (poll() on its socket, 5 ms timeout), frames
// the daemon's byte stream into 32-byte records itself (libspnav's own reader decodes a short
// read as a whole record) and hands the latest state to the 1 kHz thread through a
// TripleBuffer; read()/button()/write() never block, never allocate and never call libspnav.
// libspnav opens the connection and negotiates the protocol.
//
// ok = false: the handle is deflected and no *motion* event has been decoded for
// `stale_timeout_s` (buttons, device/config events, unknown or malformed records do not count:
// a deflected SpaceMouse streams motion events; spacenavd must be configured to repeat them,
// `repeat-interval` in /etc/spnavrc, see docs/devices.md); or the daemon closed the connection.
// Then the reader thread reconnects every `reconnect_interval_s` (counted); after a reconnect
// the handle reads at rest until the arm button is pressed again. A resting handle sends
// nothing and is ok.
//
// Start-up: a daemon that accepts and then hangs up during the handshake or within 100 ms
// of it (or that is not spacenavd) is a DeviceError naming the socket and what happened
// (exit code 2). A reconnection is checked the same way, on the reader thread.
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

#include "config/fields.hpp"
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
  double stale_timeout_s = 0.1;   // deflected and no motion event this long -> ok = false [s]
  double reconnect_interval_s = 0.5;  // between attempts to reach a daemon that went away [s]
};

bool is_signed_axis(double a);  // 1..6 or -6..-1, whole

// The keys of `haptic.spacenav` (config/fields.hpp).
template <class V>
void fields(V& v, SpacenavConfig& c) {
  namespace rule = config::rule;
  v("full_scale", c.full_scale, "counts", rule::positive(), "device counts at full deflection (SpaceNavigator: ~350)");
  v("translation_m", c.translation_m, "m", rule::non_negative(), "handle offset at full deflection");
  v("rotation_rad", c.rotation_rad, "rad", rule::in(0.0, M_PI), "handle rotation at full deflection");
  Eigen::Matrix<double, 6, 1> axes;
  for (int i = 0; i < 6; ++i) axes[i] = c.axis_map[static_cast<std::size_t>(i)];
  v("axis_map", axes, "",
    rule::number(is_signed_axis, "hold signed device axes 1..6 (e.g. [1, 2, 3, 4, 5, 6], -3 = inverted z)"),
    "for each axis of M (x, y, z, rx, ry, rz): the device axis it reads, negative to invert");
  v.apply([&] {
    for (int i = 0; i < 6; ++i) c.axis_map[static_cast<std::size_t>(i)] = static_cast<int>(axes[i]);
  });
  v("arm_button", c.arm_button, "", rule::non_negative(), "spacenavd button number that arms");
  v("disarm_button", c.disarm_button, "", rule::non_negative() & rule::differs_from(c.arm_button),
    "spacenavd button number that disarms");
  v("stale_timeout_s", c.stale_timeout_s, "s", rule::positive(), "deflected and no motion event this long: not ok (hold)");
  v("reconnect_interval_s", c.reconnect_interval_s, "s", rule::positive(),
    "between attempts to reach a daemon that went away");
}

// Strict load of `haptic.spacenav` (absent: defaults). Errors name the file and the key.
SpacenavConfig load_spacenav_config(const std::optional<config::Map>& section);
std::vector<config::FieldDoc> spacenav_keys(const std::string& prefix);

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
    std::int64_t last_motion_ns = 0;       // steady clock of the last decoded motion event
    std::uint64_t connection = 1;          // 1 at start, +1 per reconnection
    bool connected = true;
  };

  // What one record of the daemon's stream was (the counters in report()).
  enum class Record : std::uint8_t { kMotion, kButton, kOther, kMalformed };
  // Decodes one record (eight native int32, protocol v0/v1) into `s` at `now_ns`; only a
  // motion record changes the axes and last_motion_ns. Pure (public for tests).
  static Record apply(const std::array<std::int32_t, 8>& record, const SpacenavConfig& config,
                      std::int64_t now_ns, State& s);

 private:
  struct Counters {
    std::atomic<std::uint64_t> motion{0}, buttons{0}, other{0}, malformed{0}, disconnects{0}, attempts{0}, reconnects{0};
  };
  void reader_loop();
  // Reads what is there into the framing buffer and decodes complete records; false when
  // the daemon closed the connection.
  bool read_records(int fd, State& s);
  void disconnected(State& s);
  bool try_reconnect(State& s);
  bool deflected(const State& s) const;

  SpacenavConfig config_;
  std::string config_file_;
  runtime::TripleBuffer<State> state_;
  std::atomic<bool> stop_{false};
  std::thread reader_;
  // Reader thread only: bytes of a record not yet complete.
  std::array<unsigned char, 32> partial_{};
  std::size_t partial_size_ = 0;
  // 1 kHz thread only.
  State latest_;
  std::uint64_t seen_arm_ = 0;
  std::uint64_t seen_disarm_ = 0;
  std::uint64_t armed_connection_ = 1;  // the connection on which "arm" was last pressed
  std::uint64_t faults_ = 0;
  Counters counters_;
};

std::unique_ptr<HapticDevice> make_spacenav(const config::Map& device, const std::optional<config::Map>& own,
                                            const BackendContext& ctx);

}  // namespace teleop::devices
