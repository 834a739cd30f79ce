// The plugin host against real shared libraries built from probe_plugin.cpp (dlopen'ed by
// path): the ABI round trip, every start-up error, and the run-time faults that must hold.

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <teleop/driver_abi.h>

#include <fstream>
#include <unistd.h>

#include "devices/plugin/plugin_haptic_device.hpp"
#include "devices/plugin/plugin_platform.hpp"
#include "devices/registry.hpp"

namespace teleop::devices {
namespace {

config::Map section(const std::string& path, const std::string& extra, const std::string& file = "station.yaml") {
  return config::Map::from_string("backend: plugin\nplugin: {path: " + path + extra + "}", file);
}

std::unique_ptr<HapticDevice> haptic(const std::string& path, const std::string& extra = "") {
  const config::Map m = section(path, extra);
  auto device = make_haptic(m, BackendContext{});  // through the registry, as the station does
  m.finish();
  return device;
}

std::unique_ptr<VehiclePlatform> platform(const std::string& path, const std::string& extra = "") {
  const config::Map m = section(path, extra, "vehicle.yaml");
  auto device = make_platform(m, BackendContext{});
  m.finish();
  return device;
}

// The probe's own read() counter, through a second dlopen of the same file (same handle).
long probe_calls() {
  void* h = ::dlopen(PROBE_PLUGIN, RTLD_NOW | RTLD_NOLOAD);
  auto* calls = reinterpret_cast<long (*)()>(::dlsym(h, "probe_calls"));
  const long n = calls();
  ::dlclose(h);
  return n;
}

std::string start_error(const std::function<void()>& start) {
  try {
    start();
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "started";
}

// One row per way a plugin can refuse to start: the cause the message must carry.
TEST(PluginHost, StartUpErrorsNameDeviceFileAndCause) {
  const std::string not_a_library = "/tmp/teleop_not_a_library_" + std::to_string(::getpid()) + ".so";
  std::ofstream(not_a_library) << "# not a library: a text file longer than an ELF header (64 bytes), "
                                  "so dlopen reads it and refuses it\n";
  struct Row { std::string path, extra, cause; };
  const Row rows[] = {
      {"/nonexistent/driver.so", "", "cannot open the plugin file: No such file or directory"},
      {"/tmp", "", "the plugin path is not a regular file"},
      {not_a_library, "", "not a loadable shared library: " + not_a_library + ": invalid ELF header"},
      {PROBE_NO_READ_PLUGIN, "", "missing symbol 'teleop_haptic_read' (is it a teleop driver of this kind, exported extern \"C\"?)"},
      {PROBE_ABI_99_PLUGIN, "", "ABI version 99, this host speaks 1 (rebuild the plugin against this release's <teleop/driver_abi.h>)"},
      {PROBE_PLUGIN, ", config: {create: fails}", "create() failed: probe: no device on /dev/ttyPROBE"},
      {PROBE_PLUGIN, ", config: {create: throws}", "create() threw: probe: driver init exploded"},
  };
  for (const Row& row : rows) {
    const std::string what = start_error([&] { haptic(row.path, row.extra); });
    EXPECT_EQ(what, "haptic device 'plugin' (station.yaml, plugin " + row.path + "): " + row.cause);
  }
  ::unlink(not_a_library.c_str());
  EXPECT_EQ(start_error([&] { platform(PROBE_NO_READ_PLUGIN); }),
            "vehicle platform 'plugin' (vehicle.yaml, plugin " PROBE_NO_READ_PLUGIN "): missing symbol "
            "'teleop_platform_read' (is it a teleop driver of this kind, exported extern \"C\"?)");
}

TEST(PluginHost, MissingPluginSectionIsAConfigError) {
  const config::Map m = config::Map::from_string("backend: plugin", "station.yaml");
  try {
    make_haptic(m, BackendContext{});
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "station.yaml: 'plugin' = (absent) is required with backend 'plugin' (path: <driver.so>)");
  }
}

TEST(PluginHost, HapticReadingButtonAndInfoCrossTheAbi) {
  auto device = haptic(PROBE_PLUGIN, ", config: {mode: ok}");
  const HandleReading r = device->read(0.5);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.X_MH.p, math::Vec3(0.5, 1.0, 1.5));
  EXPECT_EQ(r.X_MH.R, math::Mat3::Identity());
  EXPECT_EQ(device->button(0.5), DeviceButton::kArm);  // the probe presses arm on its first read
  device->read(0.501);
  EXPECT_EQ(device->button(0.501), DeviceButton::kNone);
  device->write(0.501, Wrench::Zero());
  EXPECT_FALSE(device->report().renders_force);  // the probe says it renders none
  EXPECT_EQ(device->report().backend, std::string("plugin:") + PROBE_PLUGIN);
}

// Each row: a run-time fault; the reading must be not ok (hold), and the host must survive.
TEST(PluginHost, RunTimeFaultsHoldNeverCrash) {
  for (const std::string mode : {"read_error", "read_throws", "not_ok", "nan_pose"}) {
    auto device = haptic(PROBE_PLUGIN, ", config: {mode: " + mode + "}");
    const HandleReading r = device->read(0.25);
    EXPECT_FALSE(r.ok) << mode;
    EXPECT_EQ(r.X_MH.p, math::Vec3::Zero()) << mode << ": a faulty reading carries no deflection";
    EXPECT_EQ(device->button(0.25), DeviceButton::kNone) << mode << ": no arming from a faulty reading";
    EXPECT_EQ(device->report().faults, 1u) << mode;
  }
  auto device = haptic(PROBE_PLUGIN, ", config: {mode: write_error}");
  EXPECT_TRUE(device->read(0.0).ok);
  device->write(0.0, Wrench::Zero());
  EXPECT_FALSE(device->read(0.001).ok) << "a failed write makes the next reading not ok";
}

// A driver that keeps returning the same deflected reading with ok = 1 (its hardware thread
// stopped): one row per time after the reading last changed, 1 kHz reads; the cut-off is
// stale_timeout_s (default 0.1 s). The mode-ok probe's reading changes every read: never stale.
TEST(PluginHost, FrozenDeflectedReadingIsNotOkPastTheStaleCutOff) {
  auto device = haptic(PROBE_PLUGIN, ", config: {mode: frozen}");
  struct Row { double t; bool ok; };
  int ms = 0;
  for (const Row& row : {Row{0.0, true}, Row{0.05, true}, Row{0.1, true}, Row{0.101, false}, Row{0.5, false}}) {
    HandleReading r;
    for (; ms <= static_cast<int>(std::lround(row.t * 1000)); ++ms) r = device->read(ms * 1e-3);
    EXPECT_EQ(r.ok, row.ok) << row.t << " s after the last change";
    if (!row.ok) {
      EXPECT_EQ(r.X_MH.p, math::Vec3::Zero()) << "a stale reading carries a deflection";
    }
  }
  double stale = -1;
  for (const auto& [k, v] : device->report().figures)
    if (k == "stale_readings") stale = v;
  EXPECT_EQ(stale, 400);  // reads at 0.101 .. 0.5 s, 1 kHz
  auto moving = haptic(PROBE_PLUGIN, ", config: {mode: ok}");
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(moving->read(1.0 + i * 1e-3).ok);
  auto disabled = haptic(PROBE_PLUGIN, ", stale_timeout_s: 0, config: {mode: frozen}");
  for (int i = 0; i < 300; ++i) ASSERT_TRUE(disabled->read(1.0 + i * 1e-3).ok);
}

TEST(PluginHost, CallsOverBudgetFaultTheDeviceAndStopCallingIt) {
  // Each read() spins 1000 us against a 100 us budget: 10x over, whatever the machine's load.
  auto device = haptic(PROBE_PLUGIN, ", call_budget_us: 100, overrun_limit: 3, config: {mode: slow, spin_us: 1000}");
  const long before = probe_calls();
  EXPECT_TRUE(device->read(0.000).ok);   // slow, not yet repeatedly
  EXPECT_TRUE(device->read(0.001).ok);
  EXPECT_FALSE(device->read(0.002).ok);  // third consecutive overrun: faulted
  EXPECT_FALSE(device->read(0.003).ok);
  EXPECT_EQ(probe_calls() - before, 3) << "a faulted plugin is not called again";
  const DeviceReport report = device->report();
  const auto figure = [&](const std::string& name) {
    for (const auto& [key, value] : report.figures)
      if (key == name) return value;
    return -1.0;
  };
  EXPECT_EQ(figure("faulted"), 1.0);
  EXPECT_EQ(figure("calls_over_budget"), 3.0);
  EXPECT_GE(figure("read_us_p99.9"), 1000.0);  // the spin is the floor of the recorded time
}

TEST(PluginHost, PlatformReadingAndCommandCrossTheAbi) {
  auto vehicle = platform(PROBE_PLUGIN, ", config: {mode: ok}");
  const PlatformReading r = vehicle->read(2.0);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.X_WS.p, math::Vec3(0, 0, 2.0));
  EXPECT_EQ(r.wrench_ext_S[0], -4.0);
  EXPECT_TRUE(r.in_contact);
  PlatformCommand command;
  command.u_S << 1, 2, 3, 4, 5, 6;
  command.X_WSref.p = math::Vec3(7, 8, 9);
  command.X_WSref.R = math::exp_so3<double>(math::Vec3(0, 0, M_PI / 2));
  command.v_ref_W = math::Vec3(0.1, 0.2, 0.3);
  vehicle->write(2.0, command);
  void* h = ::dlopen(PROBE_PLUGIN, RTLD_NOW | RTLD_NOLOAD);
  const auto* last = reinterpret_cast<const teleop_platform_command* (*)()>(::dlsym(h, "probe_last_command"))();
  EXPECT_EQ(last->u_S[5], 6.0);
  EXPECT_EQ(last->p_WSref[1], 8.0);
  EXPECT_NEAR(last->q_WSref[0], std::sqrt(0.5), 1e-15);  // 90 deg about z: w = z = 1/sqrt(2)
  EXPECT_NEAR(last->q_WSref[3], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(last->v_ref_W[2], 0.3);
  ::dlclose(h);
  auto faulty = platform(PROBE_PLUGIN, ", config: {mode: read_throws}");
  EXPECT_FALSE(faulty->read(0.0).ok);
}

}  // namespace
}  // namespace teleop::devices
