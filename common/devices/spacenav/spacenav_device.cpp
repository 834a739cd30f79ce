#include "devices/spacenav/spacenav_device.hpp"

#include <poll.h>
#include <spnav.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace teleop::devices {
namespace {

// libspnav holds its connection in globals: one device per process.
std::atomic<bool> g_connection_in_use{false};

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string socket_libspnav_tries() {
  const char* env = std::getenv("SPNAV_SOCKET");
  return env ? std::string(env) + " ($SPNAV_SOCKET)"
             : std::string("/var/run/spnav.sock (or 'socket =' in /etc/spnavrc)");
}

// The daemon closed the connection: readable, but no byte to read.
bool peer_closed(int fd) {
  char byte = 0;
  return recv(fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT) == 0;
}

void apply(const spnav_event& ev, const SpacenavConfig& config, SpacenavDevice::State& s) {
  if (ev.type == SPNAV_EVENT_MOTION) {
    const int values[6] = {ev.motion.x, ev.motion.y, ev.motion.z, ev.motion.rx, ev.motion.ry, ev.motion.rz};
    std::copy(values, values + 6, s.axes.begin());
  } else if (ev.type == SPNAV_EVENT_BUTTON && ev.button.press) {
    if (ev.button.bnum == config.arm_button) ++s.arm_presses;
    if (ev.button.bnum == config.disarm_button) ++s.disarm_presses;
  }
}

}  // namespace

SpacenavConfig load_spacenav_config(const std::optional<config::Map>& section) {
  SpacenavConfig c;
  if (!section) return c;
  const config::Map& m = *section;
  c.full_scale = config::positive(m, "full_scale", m.get<double>("full_scale", c.full_scale));
  c.translation_m = config::non_negative(m, "translation_m", m.get<double>("translation_m", c.translation_m));
  c.rotation_rad = config::in_range(m, "rotation_rad", m.get<double>("rotation_rad", c.rotation_rad), 0.0, M_PI);
  const std::vector<double> identity(c.axis_map.begin(), c.axis_map.end());
  const std::vector<double> map = m.has("axis_map") ? m.required_vector("axis_map", 6) : identity;
  for (std::size_t i = 0; i < 6; ++i) {
    const double a = map[i];
    m.check("axis_map", a == std::round(a) && std::abs(a) >= 1 && std::abs(a) <= 6, a,
            "must hold signed device axes 1..6 (e.g. [1, 2, 3, 4, 5, 6], -3 = inverted z)");
    c.axis_map[i] = static_cast<int>(a);
  }
  c.arm_button = config::non_negative(m, "arm_button", m.get<int>("arm_button", c.arm_button));
  c.disarm_button = config::non_negative(m, "disarm_button", m.get<int>("disarm_button", c.disarm_button));
  m.check("disarm_button", c.disarm_button != c.arm_button, c.disarm_button, "must differ from 'arm_button'");
  c.stale_timeout_s = config::positive(m, "stale_timeout_s", m.get<double>("stale_timeout_s", c.stale_timeout_s));
  return c;
}

SpacenavDevice::SpacenavDevice(SpacenavConfig config, std::string config_file)
    : config_(config), config_file_(std::move(config_file)) {
  const std::string device = "haptic device 'spacenav' (" + config_file_ + ")";
  if (g_connection_in_use.exchange(true)) {
    throw DeviceError(device + ": libspnav allows one connection per process and it is in use");
  }
  if (spnav_open() == -1) {
    const int err = errno;
    g_connection_in_use = false;
    throw DeviceError(device + ": cannot connect to spacenavd at " + socket_libspnav_tries() + ": " +
                      std::strerror(err) + "; is spacenavd running? (systemctl start spacenavd)");
  }
  latest_.last_event_ns = steady_ns();
  state_.write(latest_);
  reader_ = std::thread([this] { reader_loop(); });
}

SpacenavDevice::~SpacenavDevice() {
  stop_ = true;
  reader_.join();
  spnav_close();
  g_connection_in_use = false;
}

void SpacenavDevice::reader_loop() {
  State s = latest_;
  pollfd p{spnav_fd(), POLLIN, 0};
  while (!stop_.load(std::memory_order_relaxed)) {
    const int r = poll(&p, 1, 5);  // 5 ms: how soon a stop request is seen
    if (r <= 0) continue;          // timeout or EINTR
    if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) || peer_closed(p.fd)) {
      s.connected = false;
      state_.write(s);
      return;
    }
    spnav_event ev;
    while (spnav_poll_event(&ev) != 0) {
      apply(ev, config_, s);
      events_.fetch_add(1, std::memory_order_relaxed);
    }
    s.last_event_ns = steady_ns();
    state_.write(s);
  }
}

bool SpacenavDevice::deflected(const State& s) const {
  return std::any_of(s.axes.begin(), s.axes.end(), [](int v) { return v != 0; });
}

HandleReading SpacenavDevice::read(double /*t*/) {
  state_.read(latest_);
  math::Vec6 u;  // deflection per axis of M, [-1, 1] of full scale
  for (int i = 0; i < 6; ++i) {
    const int a = config_.axis_map[i];
    const double counts = latest_.axes[std::abs(a) - 1] * (a < 0 ? -1.0 : 1.0);
    u[i] = std::clamp(counts / config_.full_scale, -1.0, 1.0);
  }
  HandleReading r;
  r.X_MH.p = config_.translation_m * u.head<3>();
  r.X_MH.R = math::exp_so3<double>(config_.rotation_rad * u.tail<3>());
  const double silent_s = 1e-9 * static_cast<double>(steady_ns() - latest_.last_event_ns);
  r.ok = latest_.connected && !(deflected(latest_) && silent_s > config_.stale_timeout_s);
  if (!r.ok) ++faults_;
  return r;
}

void SpacenavDevice::write(double /*t*/, const Wrench& /*tau_fb_M*/) {}

DeviceButton SpacenavDevice::button(double /*t*/) {
  // Disarm wins if both were pressed since the last cycle: the safe one.
  if (latest_.disarm_presses != seen_disarm_) {
    seen_disarm_ = latest_.disarm_presses;
    seen_arm_ = latest_.arm_presses;
    return DeviceButton::kDisarm;
  }
  if (latest_.arm_presses != seen_arm_) {
    seen_arm_ = latest_.arm_presses;
    return DeviceButton::kArm;
  }
  return DeviceButton::kNone;
}

DeviceReport SpacenavDevice::report() const {
  return {"spacenav", false, {{"events", static_cast<double>(events_.load())}}, faults_};
}

std::unique_ptr<HapticDevice> make_spacenav(const config::Map& device, const std::optional<config::Map>& own,
                                            const BackendContext& /*ctx*/) {
  return std::make_unique<SpacenavDevice>(load_spacenav_config(own), device.display_name());
}

}  // namespace teleop::devices
