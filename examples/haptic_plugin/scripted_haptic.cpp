// A scripted haptic device as a teleop driver plugin: the handle oscillates along one axis of M,
// amplitude * sin(2 pi (t - t0) / period) with t0 the first read, and "arm" is pressed once at
// arm_at_s. It renders no force. Its config (the `plugin.config` subtree, as YAML text):
//   axis: 0          # 0..2 translation x, y, z of M [m]; 3..5 rotation about x, y, z [rad]
//   amplitude: 0.02  # [m] or [rad]
//   period_s: 4.0
//   arm_at_s: 0.5
// The pattern any driver follows: parse and validate in create() (return NULL with a message,
// never let an exception out), keep read()/write() to copying.

#include <teleop/driver_abi.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <exception>

namespace {

struct Script {
  int axis = 0;
  double amplitude = 0.02;
  double period_s = 4.0;
  double arm_at_s = 0.5;
  double t0 = NAN;  // first read
  bool armed = false;
};

Script parse(const char* yaml) {
  Script s;
  const YAML::Node n = YAML::Load(yaml);
  if (n["axis"]) s.axis = n["axis"].as<int>();
  if (n["amplitude"]) s.amplitude = n["amplitude"].as<double>();
  if (n["period_s"]) s.period_s = n["period_s"].as<double>();
  if (n["arm_at_s"]) s.arm_at_s = n["arm_at_s"].as<double>();
  if (s.axis < 0 || s.axis > 5) throw std::runtime_error("axis must be in 0..5");
  if (!(s.period_s > 0)) throw std::runtime_error("period_s must be > 0");
  return s;
}

}  // namespace

extern "C" {

uint32_t teleop_driver_abi_version(void) { return TELEOP_DRIVER_ABI_VERSION; }

void* teleop_haptic_create(const char* config_yaml, double /*rate_hz*/, teleop_haptic_info* info, char* error,
                           size_t error_size) {
  try {
    info->renders_force = 0;
    return new Script(parse(config_yaml));
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "scripted_haptic: %s", e.what());
    return nullptr;
  }
}

int teleop_haptic_read(void* driver, double t, teleop_haptic_reading* out) {
  Script& s = *static_cast<Script*>(driver);
  if (std::isnan(s.t0)) s.t0 = t;
  const double x = s.amplitude * std::sin(2.0 * M_PI * (t - s.t0) / s.period_s);
  if (s.axis < 3) {
    out->p_MH[s.axis] = x;
  } else {  // rotation by x [rad] about axis (s.axis - 3) of M
    out->q_MH[0] = std::cos(x / 2);
    out->q_MH[1 + s.axis - 3] = std::sin(x / 2);
  }
  if (!s.armed && t - s.t0 >= s.arm_at_s) {
    s.armed = true;
    out->button = TELEOP_BUTTON_ARM;
  }
  return TELEOP_DRIVER_OK;
}

int teleop_haptic_write(void* /*driver*/, double /*t*/, const double* /*tau_fb_M*/) { return TELEOP_DRIVER_OK; }

void teleop_haptic_destroy(void* driver) { delete static_cast<Script*>(driver); }

}  // extern "C"
