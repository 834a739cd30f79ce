// The SpaceMouse backend against a stand-in spacenavd speaking the daemon's socket protocol,
// with Debian's real libspnav as the client (SPNAV_SOCKET redirects it to the stand-in).

#include "devices/spacenav/spacenav_device.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <thread>

#include "runtime/process_signals.hpp"
#include "spacenavd_stand_in.hpp"
#include "wait.hpp"

namespace teleop::devices {
namespace {

using Clock = std::chrono::steady_clock;
using test::HangUp;
using test::SpacenavdStandIn;

// As every service does first thing (service_main.hpp): libspnav writes to a socket the
// daemon may have closed.
const bool kSigpipeIgnored = runtime::ignore_sigpipe();

std::string socket_path() { return "/tmp/teleop_spnav_test_" + std::to_string(::getpid()) + ".sock"; }

// Polls `condition` at 1 kHz (as the station's loop would) until true or `timeout`.
// 2 s: the device's latencies are <= 0.3 s (libspnav's protocol timeout), on a loaded machine.
bool await(const std::function<bool()>& condition, std::chrono::milliseconds timeout = std::chrono::seconds(2)) {
  return testing::wait_until(condition, timeout, std::chrono::milliseconds(1));
}

struct Connected {
  explicit Connected(SpacenavConfig config = {}) : daemon(socket_path()) {
    EXPECT_TRUE(kSigpipeIgnored);
    ::setenv("SPNAV_SOCKET", daemon.socket_path().c_str(), 1);
    device = std::make_unique<SpacenavDevice>(config, "station.yaml");
    EXPECT_TRUE(daemon.await_client(std::chrono::seconds(2)));
  }
  // Sends one motion event and waits until the device's reading reflects it.
  HandleReading move(const std::array<int, 6>& axes, const std::function<bool(const HandleReading&)>& arrived) {
    daemon.motion(axes);
    HandleReading r;
    EXPECT_TRUE(await([&] { return arrived(r = device->read(0.0)); }));
    return r;
  }
  SpacenavdStandIn daemon;
  std::unique_ptr<SpacenavDevice> device;
};

math::Vec6 offset(const HandleReading& r) {
  math::Vec6 x;
  x << r.X_MH.p, math::log_so3(r.X_MH.R);
  return x;
}

TEST(SpacenavDevice, NegotiatesProtocolOneAndRendersNoForce) {
  Connected c;
  EXPECT_EQ(c.daemon.requested_protocol(), 1);  // libspnav 1.x asks for protocol v1
  EXPECT_FALSE(c.device->report().renders_force);
  EXPECT_EQ(c.device->report().backend, "spacenav");
  const HandleReading r = c.device->read(0.0);  // at rest, nothing sent yet: idle and ok
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(offset(r), math::Vec6::Zero());
}

// Each row: one device axis deflected to half scale -> which axis of X_MH moves, and how far.
TEST(SpacenavDevice, DeflectionMapsToHandleOffsetPerAxisWithScale) {
  SpacenavConfig config;
  config.full_scale = 400.0;
  config.translation_m = 0.1;   // half deflection -> 0.05 m
  config.rotation_rad = 0.4;    // half deflection -> 0.2 rad
  config.axis_map = {-3, 1, 2, 6, -4, 5};  // M.x = -dev z, M.y = dev x, ..., M.ry = -dev rx
  Connected c(config);
  struct Row { int device_axis; int m_axis; double expected; };
  const Row rows[] = {{2, 0, -0.05}, {0, 1, 0.05}, {1, 2, 0.05}, {5, 3, 0.2}, {3, 4, -0.2}, {4, 5, 0.2}};
  for (const Row& row : rows) {
    std::array<int, 6> axes{};
    axes[row.device_axis] = 200;
    const HandleReading r = c.move(axes, [&](const HandleReading& h) { return offset(h)[row.m_axis] != 0.0; });
    math::Vec6 expected = math::Vec6::Zero();
    expected[row.m_axis] = row.expected;
    // 1e-12: exp_so3/log_so3 round trip of a 0.2 rad rotation, double precision
    EXPECT_LT((offset(r) - expected).norm(), 1e-12) << "device axis " << row.device_axis << ": " << offset(r).transpose();
    EXPECT_TRUE(r.ok);
    c.move({}, [](const HandleReading& h) { return offset(h).isZero(); });
  }
}

TEST(SpacenavDevice, DeflectionBeyondFullScaleIsClamped) {
  SpacenavConfig config;  // full_scale 350, translation 0.05 m
  Connected c(config);
  const HandleReading r = c.move({700, 0, 0, 0, 0, 0}, [](const HandleReading& h) { return h.X_MH.p.x() != 0.0; });
  EXPECT_DOUBLE_EQ(r.X_MH.p.x(), config.translation_m);
}

TEST(SpacenavDevice, ButtonsArmAndDisarmOncePerPress) {
  SpacenavConfig config;
  config.arm_button = 0;
  config.disarm_button = 1;
  Connected c(config);
  const auto pressed = [&](DeviceButton expected) {
    return await([&] {
      c.device->read(0.0);
      return c.device->button(0.0) == expected;
    });
  };
  c.daemon.button(0, true);
  EXPECT_TRUE(pressed(DeviceButton::kArm));
  c.daemon.button(0, false);  // a release is no press
  c.daemon.button(7, true);   // an unmapped button does nothing
  c.daemon.motion({1, 0, 0, 0, 0, 0});  // a marker after both: once it is read, both were too
  ASSERT_TRUE(await([&] { return c.device->read(0.0).X_MH.p.x() != 0.0; }));
  EXPECT_EQ(c.device->button(0.0), DeviceButton::kNone);
  c.daemon.button(1, true);
  EXPECT_TRUE(pressed(DeviceButton::kDisarm));
  EXPECT_EQ(c.device->button(0.0), DeviceButton::kNone);
}

// The daemon stops: the reading is not ok within 100 ms + one 1 kHz period (in practice at the
// reader's next poll() wake-up, which the hang-up ends at once).
TEST(SpacenavDevice, DaemonStopsThenReadingNotOkWithin100msPlusOnePeriod) {
  Connected c;
  c.move({100, 0, 0, 0, 0, 0}, [](const HandleReading& h) { return h.X_MH.p.x() != 0.0; });
  const auto stopped = Clock::now();
  c.daemon.stop();
  ASSERT_TRUE(await([&] { return !c.device->read(0.0).ok; }));
  const double latency_s = std::chrono::duration<double>(Clock::now() - stopped).count();
  // 0.101 s: the brief's 100 ms + one period; our 1 ms polling adds at most one more period
  // plus the VM's sleep lateness (p99.9 ~3 ms measured on this machine).
  EXPECT_LT(latency_s, 0.101 + 0.001 + 0.003);
  EXPECT_FALSE(c.device->read(0.0).ok);  // latched
  EXPECT_GT(c.device->report().faults, 0u);
}

// A deflected handle that stops streaming is stale; a resting one that sends nothing is fine.
TEST(SpacenavDevice, DeflectedAndSilentGoesStaleRestingDoesNot) {
  SpacenavConfig config;
  config.stale_timeout_s = 0.05;
  Connected c(config);
  c.move({0, 0, 0, 0, 0, 0}, [](const HandleReading&) { return true; });
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // the silence under test, 3x the timeout
  EXPECT_TRUE(c.device->read(0.0).ok) << "a resting handle is silent by design";

  const auto sent = Clock::now();
  c.move({0, 50, 0, 0, 0, 0}, [](const HandleReading& h) { return h.X_MH.p.y() != 0.0; });
  ASSERT_TRUE(await([&] { return !c.device->read(0.0).ok; }));
  const double stale_after_s = std::chrono::duration<double>(Clock::now() - sent).count();
  EXPECT_GE(stale_after_s, config.stale_timeout_s);
  EXPECT_LT(stale_after_s, config.stale_timeout_s + 0.001 + 0.003);  // one period + VM lateness as above
  c.move({0, 60, 0, 0, 0, 0}, [](const HandleReading& h) { return h.ok; });  // streaming again: ok
}

TEST(SpacenavDevice, DaemonNotRunningIsDeviceErrorNamingDeviceFileAndCause) {
  const std::string missing = "/tmp/teleop_spnav_nobody_" + std::to_string(::getpid()) + ".sock";
  ::setenv("SPNAV_SOCKET", missing.c_str(), 1);
  try {
    SpacenavDevice device(SpacenavConfig{}, "station.yaml");
    FAIL() << "connected to nothing";
  } catch (const DeviceError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'spacenav'"), std::string::npos) << what;
    EXPECT_NE(what.find("station.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find(missing), std::string::npos) << what;
    EXPECT_NE(what.find("spacenavd running?"), std::string::npos) << what;
  }
}

double figure(const DeviceReport& r, const std::string& name) {
  for (const auto& [k, v] : r.figures)
    if (k == name) return v;
  ADD_FAILURE() << "no figure " << name;
  return -1;
}

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// One row per point of the handshake at which the daemon hangs up: the device does not start,
// and says which socket and what happened (the service exits 2 with that line); no SIGPIPE.
TEST(SpacenavDevice, DaemonHangingUpDuringTheHandshakeIsDeviceErrorNamingSocketAndWhat) {
  ASSERT_TRUE(kSigpipeIgnored);
  struct Row { HangUp point; const char* what; };
  for (const Row& row : {Row{HangUp::kOnAccept, "before answering the protocol request"},
                         Row{HangUp::kAfterRequest, "before answering the protocol request"},
                         Row{HangUp::kMidReply, "before answering the protocol request"},
                         Row{HangUp::kAfterReply, "after granting protocol v1"}}) {
    SpacenavdStandIn daemon(socket_path(), row.point);
    ::setenv("SPNAV_SOCKET", daemon.socket_path().c_str(), 1);
    try {
      SpacenavDevice device(SpacenavConfig{}, "station.yaml");
      ADD_FAILURE() << "started on a daemon that hung up: " << row.what;
    } catch (const DeviceError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("'spacenav' (station.yaml)"), std::string::npos) << what;
      EXPECT_NE(what.find("spacenavd at " + daemon.socket_path() + " ($SPNAV_SOCKET)"), std::string::npos) << what;
      EXPECT_NE(what.find("closed it during the handshake (" + std::string(row.what)), std::string::npos) << what;
    }
    EXPECT_TRUE(daemon.await_hang_up(std::chrono::seconds(2)));
  }
  // The connection was released each time: a well-behaved daemon is accepted afterwards.
  Connected c;
  EXPECT_TRUE(c.device->read(0.0).ok);
}

// Full +x, then only non-motion traffic every 20 ms (button releases, device and config
// events, unknown types): the deflection is stale 100 ms after the last motion event, as if
// the daemon were silent. Judged without the observer's lateness: the motion event is
// decoded after `sent` and before `arrived` (the reading showed it), and read() judges with
// its own clock, after the time taken just before the call. So every ok reading began before
// arrived + stale_timeout + one 1 kHz period, and every not-ok one after sent + stale_timeout.
TEST(SpacenavDevice, NonMotionTrafficDoesNotKeepAStaleDeflectionAlive) {
  SpacenavConfig config;
  Connected c(config);
  const auto sent = Clock::now();
  c.move({350, 0, 0, 0, 0, 0}, [](const HandleReading& h) { return h.X_MH.p.x() > 0.0; });
  const auto arrived = Clock::now();
  int records = 0;
  const std::array<int, 8> traffic[] = {{2, 5, 0, 0, 0, 0, 0, 0},   // release of button 5
                                        {3, 0, 1, 0x200, 0x46d, 0xc626, 0, 0},  // device added
                                        {4, 0, 0, 0, 0, 0, 0, 0},   // config changed
                                        {9, 0, 0, 0, 0, 0, 0, 0},   // unknown type
                                        {-1, 0, 0, 0, 0, 0, 0, 0}};  // not a type
  auto next_send = Clock::now();
  Clock::time_point last_ok = arrived, first_not_ok{};
  while (seconds_since(sent) < 1.0) {
    if (Clock::now() >= next_send) {
      c.daemon.record(traffic[records++ % 5]);
      next_send += std::chrono::milliseconds(20);
    }
    const auto before = Clock::now();
    if (c.device->read(0.0).ok) {
      last_ok = before;
    } else {
      first_not_ok = Clock::now();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // poll interval: reads at 1 kHz, bounded at 1 s
  }
  ASSERT_NE(first_not_ok, Clock::time_point{}) << "still ok 1 s after the last motion event";
  const auto ms = [&](Clock::time_point t) { return std::chrono::duration<double, std::milli>(t - sent).count(); };
  std::printf("[figures] after the last motion event (sent at 0, read back at %.2f ms): last ok reading begun at "
              "%.2f ms, first not ok at %.2f ms; %d non-motion records in between\n",
              ms(arrived), ms(last_ok), ms(first_not_ok), records);
  EXPECT_LE(std::chrono::duration<double>(last_ok - arrived).count(), config.stale_timeout_s + 0.001);
  EXPECT_GE(std::chrono::duration<double>(first_not_ok - sent).count(), config.stale_timeout_s);
  EXPECT_GE(records, 4) << "the traffic under test was not sent";
  const DeviceReport r = c.device->report();
  EXPECT_EQ(figure(r, "motion_events"), 1);
  EXPECT_GE(figure(r, "button_events") + figure(r, "other_events") + figure(r, "malformed_records"), 4);
  EXPECT_GE(figure(r, "malformed_records"), 1);  // the unknown types are counted
}

// The stream is framed into 32-byte records whatever the daemon's write sizes: a record split
// over two writes is decoded once, whole. A stream misaligned by junk decodes to records of
// unknown type (what was an axis or a period is read as the type): counted, never motion, so
// the deflection goes stale as if the daemon were silent.
TEST(SpacenavDevice, ShortAndMisalignedRecordsNeverDecodeAsMotion) {
  SpacenavConfig config;
  Connected c(config);
  const std::int32_t motion[8] = {0, 0, 175, 0, 0, 0, 0, 16};  // half +y
  c.daemon.raw(motion, 12);  // a short record: nothing to decode yet
  ASSERT_FALSE(await([&] { return figure(c.device->report(), "malformed_records") +
                                      figure(c.device->report(), "motion_events") > 0; },
                     std::chrono::milliseconds(50)))
      << "a short record was decoded";
  c.daemon.raw(reinterpret_cast<const char*>(motion) + 12, 20);
  HandleReading r;
  ASSERT_TRUE(await([&] { return (r = c.device->read(0.0)).X_MH.p.y() != 0.0; }));
  EXPECT_DOUBLE_EQ(r.X_MH.p.y(), 0.5 * config.translation_m);
  EXPECT_EQ(figure(c.device->report(), "motion_events"), 1);

  const std::int32_t junk = 0x12345678;
  c.daemon.raw(&junk, sizeof junk);
  for (int i = 0; i < 5; ++i) c.daemon.motion({350, -350, 350, 350, 350, 350}, 16);
  ASSERT_TRUE(await([&] { return figure(c.device->report(), "malformed_records") >= 5; }));
  EXPECT_EQ(figure(c.device->report(), "motion_events"), 1) << "a misaligned record decoded as motion";
  EXPECT_DOUBLE_EQ(c.device->read(0.0).X_MH.p.y(), 0.5 * config.translation_m);
  // Stale as if silent (the cut-off's timing is the previous test's).
  EXPECT_TRUE(await([&] { return !c.device->read(0.0).ok; }));
}

// spacenavd restarts: the reading is not ok while it is away, the device reconnects by itself
// within one reconnect interval (+ the handshake), counts it, and the handle reads at rest
// until "arm" is pressed on the new connection.
TEST(SpacenavDevice, DaemonRestartReconnectsCountsAndStaysAtRestUntilArmed) {
  SpacenavConfig config;
  config.reconnect_interval_s = 0.2;
  auto c = std::make_unique<Connected>(config);
  c->move({0, 0, 200, 0, 0, 0}, [](const HandleReading& h) { return h.X_MH.p.z() > 0.0; });
  const auto stopped = Clock::now();
  c->daemon.stop();
  ASSERT_TRUE(await([&] { return !c->device->read(0.0).ok; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the daemon stays away 2.5 intervals
  EXPECT_FALSE(c->device->read(0.0).ok);
  const auto restarted = Clock::now();
  SpacenavdStandIn again(c->daemon.socket_path());
  ASSERT_TRUE(again.await_client(std::chrono::seconds(2)));
  ASSERT_TRUE(await([&] { return c->device->read(0.0).ok; }));
  const double reconnect_s = seconds_since(restarted);
  std::printf("[figures] reconnected %.1f ms after the daemon came back (interval %.0f ms)\n", reconnect_s * 1e3,
              config.reconnect_interval_s * 1e3);
  // One interval, libspnav's 300 ms protocol timeout at most for the handshake, 100 ms for
  // the threads' scheduling on the loaded 2-core VM.
  EXPECT_LT(reconnect_s, config.reconnect_interval_s + 0.3 + 0.1);
  EXPECT_EQ(figure(c->device->report(), "reconnects"), 1);
  // Bounded rate: at most one attempt per interval while the daemon was away, + the last.
  const double away_s = seconds_since(stopped);
  EXPECT_LE(figure(c->device->report(), "reconnect_attempts"), away_s / config.reconnect_interval_s + 1);
  EXPECT_EQ(figure(c->device->report(), "disconnects"), 1);
  again.motion({0, 0, 200, 0, 0, 0});
  ASSERT_TRUE(await([&] { return figure(c->device->report(), "motion_events") >= 2; }));
  HandleReading r = c->device->read(0.0);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.X_MH.p, math::Vec3::Zero()) << "motion before the operator armed again";
  again.button(config.arm_button, true);
  ASSERT_TRUE(await([&] {
    c->device->read(0.0);
    return c->device->button(0.0) == DeviceButton::kArm;
  }));
  again.motion({0, 0, 200, 0, 0, 0});
  ASSERT_TRUE(await([&] { return (r = c->device->read(0.0)).X_MH.p.z() > 0.0; }));
  EXPECT_TRUE(r.ok);
  c->device.reset();  // before `again` goes, as a station stops before its daemon
}

TEST(SpacenavConfig, BadKeysNameFileKeyAndRule) {
  const auto error = [](const std::string& yaml) {
    const config::Map root = config::Map::from_string(yaml, "station.yaml");
    try {
      load_spacenav_config(root.optional_child("spacenav"));
      root.finish();
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("spacenav: {axis_map: [1, 2, 7, 4, 5, 6]}"),
            "station.yaml: 'spacenav.axis_map' = 7 must hold signed device axes 1..6 (e.g. [1, 2, 3, 4, 5, 6], -3 = "
            "inverted z) (entry 2)");
  EXPECT_EQ(error("spacenav: {full_scale: 0}"), "station.yaml: 'spacenav.full_scale' = 0 must be > 0");
  EXPECT_EQ(error("spacenav: {reconnect_interval_s: 0}"), "station.yaml: 'spacenav.reconnect_interval_s' = 0 must be > 0");
  EXPECT_EQ(error("spacenav: {arm_button: 2, disarm_button: 2}"),
            "station.yaml: 'spacenav.disarm_button' = 2 must differ from 'spacenav.arm_button'");
  EXPECT_EQ(error("spacenav: {full_scael: 300}"), "station.yaml: unknown key 'spacenav.full_scael' (did you mean 'spacenav.full_scale'?)");
}

}  // namespace
}  // namespace teleop::devices
