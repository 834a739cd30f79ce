// The SpaceMouse backend against a stand-in spacenavd speaking the daemon's socket protocol,
// with Debian's real libspnav as the client (SPNAV_SOCKET redirects it to the stand-in).

#include "devices/spacenav/spacenav_device.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <thread>

#include "spacenavd_stand_in.hpp"

namespace teleop::devices {
namespace {

using Clock = std::chrono::steady_clock;
using test::SpacenavdStandIn;

std::string socket_path() { return "/tmp/teleop_spnav_test_" + std::to_string(::getpid()) + ".sock"; }

// Polls `condition` at 1 kHz (as the station's loop would) until true or `timeout`.
bool await(const std::function<bool()>& condition, std::chrono::milliseconds timeout = std::chrono::seconds(2)) {
  const auto deadline = Clock::now() + timeout;
  while (!condition()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

struct Connected {
  explicit Connected(SpacenavConfig config = {}) : daemon(socket_path()) {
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
            "inverted z)");
  EXPECT_EQ(error("spacenav: {full_scale: 0}"), "station.yaml: 'spacenav.full_scale' = 0 must be > 0");
  EXPECT_EQ(error("spacenav: {arm_button: 2, disarm_button: 2}"),
            "station.yaml: 'spacenav.disarm_button' = 2 must differ from 'arm_button'");
  EXPECT_EQ(error("spacenav: {full_scael: 300}"), "station.yaml: unknown key 'spacenav.full_scael' (did you mean 'spacenav.full_scale'?)");
}

}  // namespace
}  // namespace teleop::devices
