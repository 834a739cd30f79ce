// The example out-of-tree plugin (examples/haptic_plugin, built against the installed SDK by
// the sdk_example_plugin_build fixture) loaded by the station's factory: its config subtree
// arrives as YAML text, its script moves the handle, its arm press comes through.

#include <gtest/gtest.h>

#include <cmath>

#include "devices/registry.hpp"

namespace teleop::devices {
namespace {

std::unique_ptr<HapticDevice> scripted(const std::string& config) {
  const config::Map m = config::Map::from_string(
      "backend: plugin\nplugin:\n  path: " EXAMPLE_PLUGIN "\n  config: " + config, "station.yaml");
  auto device = make_haptic(m, BackendContext{});
  m.finish();  // the config subtree counts as read
  return device;
}

TEST(ExamplePlugin, ScriptFromItsConfigMovesTheHandleAndArms) {
  auto device = scripted("{axis: 1, amplitude: 0.03, period_s: 2.0, arm_at_s: 0.25}");
  EXPECT_FALSE(device->report().renders_force);
  const double t0 = 100.0;  // any origin: the script starts at the first read
  EXPECT_EQ(device->read(t0).X_MH.p, math::Vec3::Zero());
  EXPECT_EQ(device->button(t0), DeviceButton::kNone);
  const HandleReading quarter = device->read(t0 + 0.5);  // a quarter period: the full amplitude
  EXPECT_TRUE(quarter.ok);
  EXPECT_EQ(device->button(t0 + 0.5), DeviceButton::kArm);  // arm_at_s passed
  // 1e-15: sin(pi/2) * 0.03 in double precision
  EXPECT_NEAR(quarter.X_MH.p.y(), 0.03, 1e-15);
  EXPECT_EQ(quarter.X_MH.p.x(), 0.0);
  EXPECT_EQ(device->button(t0 + 0.6), DeviceButton::kNone);  // once
}

TEST(ExamplePlugin, RotationAxisGivesARotationAboutThatAxisOfM) {
  auto device = scripted("{axis: 5, amplitude: 0.2, period_s: 4.0}");
  device->read(0.0);
  const HandleReading r = device->read(1.0);  // quarter period
  const math::Vec3 w = math::log_so3(r.X_MH.R);
  EXPECT_LT((w - math::Vec3(0, 0, 0.2)).norm(), 1e-12);  // quaternion -> matrix -> log round trip
}

TEST(ExamplePlugin, ItsOwnConfigErrorStopsTheStartNamingThePlugin) {
  try {
    scripted("{axis: 9}");
    FAIL();
  } catch (const DeviceError& e) {
    EXPECT_EQ(std::string(e.what()), "haptic device 'plugin' (station.yaml, plugin " EXAMPLE_PLUGIN
                                     "): create() failed: scripted_haptic: axis must be in 0..5");
  }
}

}  // namespace
}  // namespace teleop::devices
