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

// spacenavd's event types (libspnav src/proto.h, protocol v1; v0 sends the first three).
enum : std::int32_t { kUevMotion, kUevPress, kUevRelease, kUevDev, kUevCfg, kUevRawAxis, kUevRawButton, kUevEnd };
// A motion record's period [ms] (spacenavd's time since the previous one) beyond this is not
// a record boundary we trust: the stream is misaligned or not spacenavd's.
constexpr std::int32_t kMaxPeriodMs = 60000;
constexpr std::int32_t kMaxButton = 255;

// After libspnav's handshake: "" if the daemon is still there, else what happened. libspnav
// 1.0 reports success whatever the daemon did (a hang-up during its protocol request makes it
// fall back to protocol v0 and write to the closed socket: EPIPE, SIGPIPE being ignored).
// A daemon that closes the connection this soon after libspnav's handshake counts as one that
// hung up during it (a start-up error, not a run-time disconnect).
constexpr int kHandshakeGraceMs = 100;

std::string handshake_failure(int fd) {
  pollfd p{fd, POLLIN, 0};
  if (poll(&p, 1, kHandshakeGraceMs) == 0) return "";  // quiet and connected
  char byte = 0;
  const ssize_t n = recv(fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT);
  if (n > 0 || (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK))) return "";  // events: alive
  const std::string answered =
      spnav_protocol() > 0 ? "after granting protocol v" + std::to_string(spnav_protocol())
                           : "before answering the protocol request";
  return "the daemon accepted the connection and closed it during the handshake (" + answered +
         (n < 0 ? std::string(": ") + std::strerror(errno) : std::string()) + ")";
}

// Connects through libspnav; "" on success, else the cause (the connection is closed again).
std::string open_connection() {
  if (spnav_open() == -1) {
    return std::string("cannot connect to spacenavd at ") + socket_libspnav_tries() + ": " + std::strerror(errno) +
           "; is spacenavd running? (systemctl start spacenavd)";
  }
  const std::string failure = handshake_failure(spnav_fd());
  if (failure.empty()) return "";
  spnav_close();
  return "spacenavd at " + socket_libspnav_tries() + ": " + failure + "; is it spacenavd (1.x) listening there?";
}

}  // namespace

bool is_signed_axis(double a) { return a == std::round(a) && std::abs(a) >= 1 && std::abs(a) <= 6; }

SpacenavConfig load_spacenav_config(const std::optional<config::Map>& section) {
  SpacenavConfig c;
  if (section) config::read(*section, c, [](auto& v, SpacenavConfig& s) { fields(v, s); });
  return c;
}

SpacenavDevice::SpacenavDevice(SpacenavConfig config, std::string config_file)
    : config_(config), config_file_(std::move(config_file)) {
  const std::string device = "haptic device 'spacenav' (" + config_file_ + ")";
  if (g_connection_in_use.exchange(true)) {
    throw DeviceError(device + ": libspnav allows one connection per process and it is in use");
  }
  const std::string failure = open_connection();
  if (!failure.empty()) {
    g_connection_in_use = false;
    throw DeviceError(device + ": " + failure);
  }
  latest_.last_motion_ns = steady_ns();
  state_.write(latest_);
  reader_ = std::thread([this] { reader_loop(); });
}

SpacenavDevice::~SpacenavDevice() {
  stop_ = true;
  reader_.join();
  spnav_close();
  g_connection_in_use = false;
}

SpacenavDevice::Record SpacenavDevice::apply(const std::array<std::int32_t, 8>& r, const SpacenavConfig& config,
                                             std::int64_t now_ns, State& s) {
  switch (r[0]) {
    case kUevMotion:
      if (r[7] < 0 || r[7] > kMaxPeriodMs) return Record::kMalformed;
      std::copy(r.begin() + 1, r.begin() + 7, s.axes.begin());
      s.last_motion_ns = now_ns;
      return Record::kMotion;
    case kUevPress:
    case kUevRelease:
      if (r[1] < 0 || r[1] > kMaxButton) return Record::kMalformed;
      if (r[0] == kUevPress && r[1] == config.arm_button) ++s.arm_presses;
      if (r[0] == kUevPress && r[1] == config.disarm_button) ++s.disarm_presses;
      return Record::kButton;
    default:
      return r[0] > kUevRelease && r[0] < kUevEnd ? Record::kOther : Record::kMalformed;
  }
}

bool SpacenavDevice::read_records(int fd, State& s) {
  unsigned char buffer[512];
  const ssize_t n = recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
  if (n == 0) return false;  // the daemon closed the connection
  if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR;
  const std::int64_t now = steady_ns();
  for (ssize_t i = 0; i < n; ++i) {
    partial_[partial_size_++] = buffer[i];
    if (partial_size_ < partial_.size()) continue;
    partial_size_ = 0;
    std::array<std::int32_t, 8> record;
    std::memcpy(record.data(), partial_.data(), partial_.size());
    switch (apply(record, config_, now, s)) {
      case Record::kMotion: counters_.motion.fetch_add(1, std::memory_order_relaxed); break;
      case Record::kButton: counters_.buttons.fetch_add(1, std::memory_order_relaxed); break;
      case Record::kOther: counters_.other.fetch_add(1, std::memory_order_relaxed); break;
      case Record::kMalformed: counters_.malformed.fetch_add(1, std::memory_order_relaxed); break;
    }
  }
  return true;
}

void SpacenavDevice::disconnected(State& s) {
  spnav_close();
  s.connected = false;
  s.axes.fill(0);
  partial_size_ = 0;
  counters_.disconnects.fetch_add(1, std::memory_order_relaxed);
  state_.write(s);
}

bool SpacenavDevice::try_reconnect(State& s) {
  counters_.attempts.fetch_add(1, std::memory_order_relaxed);
  if (!open_connection().empty()) return false;
  s.connected = true;
  ++s.connection;
  s.last_motion_ns = steady_ns();
  counters_.reconnects.fetch_add(1, std::memory_order_relaxed);
  state_.write(s);
  return true;
}

void SpacenavDevice::reader_loop() {
  State s = latest_;
  std::int64_t next_attempt_ns = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    if (!s.connected) {
      // Bounded rate: one attempt per reconnect_interval_s, the stop flag seen every 5 ms.
      const std::int64_t now = steady_ns();
      if (now >= next_attempt_ns && !try_reconnect(s))
        next_attempt_ns = now + static_cast<std::int64_t>(config_.reconnect_interval_s * 1e9);
      if (!s.connected) poll(nullptr, 0, 5);
      continue;
    }
    pollfd p{spnav_fd(), POLLIN, 0};
    const int r = poll(&p, 1, 5);  // 5 ms: how soon a stop request is seen
    if (r <= 0) continue;          // timeout or EINTR
    const bool alive = (p.revents & (POLLERR | POLLNVAL)) == 0 && read_records(p.fd, s);
    if (!alive) {
      disconnected(s);
      next_attempt_ns = steady_ns() + static_cast<std::int64_t>(config_.reconnect_interval_s * 1e9);
      continue;
    }
    state_.write(s);
  }
}

bool SpacenavDevice::deflected(const State& s) const {
  return std::any_of(s.axes.begin(), s.axes.end(), [](int v) { return v != 0; });
}

HandleReading SpacenavDevice::read(double /*t*/) {
  state_.read(latest_);
  // After a reconnection the handle reads at rest until "arm" is pressed on the new connection.
  const bool live = latest_.connection == armed_connection_;
  math::Vec6 u = math::Vec6::Zero();  // deflection per axis of M, [-1, 1] of full scale
  for (int i = 0; i < 6; ++i) {
    const int a = config_.axis_map[i];
    const double counts = latest_.axes[std::abs(a) - 1] * (a < 0 ? -1.0 : 1.0);
    if (live) u[i] = std::clamp(counts / config_.full_scale, -1.0, 1.0);
  }
  HandleReading r;
  r.X_MH.p = config_.translation_m * u.head<3>();
  r.X_MH.R = math::exp_so3<double>(config_.rotation_rad * u.tail<3>());
  const double silent_s = 1e-9 * static_cast<double>(steady_ns() - latest_.last_motion_ns);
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
    armed_connection_ = latest_.connection;
    return DeviceButton::kArm;
  }
  return DeviceButton::kNone;
}

DeviceReport SpacenavDevice::report() const {
  const auto n = [](const std::atomic<std::uint64_t>& c) { return static_cast<double>(c.load()); };
  return {"spacenav",
          false,
          {{"motion_events", n(counters_.motion)},
           {"button_events", n(counters_.buttons)},
           {"other_events", n(counters_.other)},
           {"malformed_records", n(counters_.malformed)},
           {"disconnects", n(counters_.disconnects)},
           {"reconnect_attempts", n(counters_.attempts)},
           {"reconnects", n(counters_.reconnects)}},
          faults_};
}

std::unique_ptr<HapticDevice> make_spacenav(const config::Map& device, const std::optional<config::Map>& own,
                                            const BackendContext& /*ctx*/) {
  return std::make_unique<SpacenavDevice>(load_spacenav_config(own), device.display_name());
}

std::vector<config::FieldDoc> spacenav_keys(const std::string& prefix) {
  SpacenavConfig c;
  return config::document(prefix, [&](auto& v) { fields(v, c); });
}

}  // namespace teleop::devices
