// A driver plugin for the host's tests. Its behaviour is picked by its config text (passed
// through as YAML, read here with plain string search so the plugin needs no YAML library):
//   mode: ok | read_error | read_throws | not_ok | slow | write_error | nan_pose | frozen
// (frozen: the same deflected reading, p = [0.01, 0, 0], on every read, with ok = 1)
//   create: ok | fails | throws
//   spin_us: <n>   (mode slow: busy time per read() [us])
// A reading in mode ok carries p = [t, 2t, 3t], the identity rotation, and an arm press on the
// first read. Built with PROBE_OMIT_READ (no teleop_*_read) or PROBE_ABI_VERSION (a wrong
// version) for the start-up error tests. probe_calls() counts read() calls (the test dlopens
// the same file to read it).

#include <teleop/driver_abi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#ifndef PROBE_ABI_VERSION
#define PROBE_ABI_VERSION TELEOP_DRIVER_ABI_VERSION
#endif

namespace {

struct Probe {
  std::string mode = "ok";
  long spin_us = 0;
  long reads = 0;
};

long g_reads = 0;

std::string value_of(const std::string& yaml, const std::string& key, const std::string& fallback) {
  const auto at = yaml.find(key + ":");
  if (at == std::string::npos) return fallback;
  std::size_t begin = yaml.find_first_not_of(" ", at + key.size() + 1);
  const std::size_t end = yaml.find_first_of(" ,}\n", begin);
  return yaml.substr(begin, end - begin);
}

void* create(const char* config_yaml, char* error, size_t error_size) {
  const std::string yaml = config_yaml;
  const std::string how = value_of(yaml, "create", "ok");
  if (how == "fails") {
    std::snprintf(error, error_size, "probe: no device on /dev/ttyPROBE");
    return nullptr;
  }
  if (how == "throws") throw std::runtime_error("probe: driver init exploded");
  auto* p = new Probe;
  p->mode = value_of(yaml, "mode", "ok");
  p->spin_us = std::atol(value_of(yaml, "spin_us", "0").c_str());
  return p;
}

// The behaviour shared by both kinds of read(): error, throw, spin, count.
int common_read(Probe& p) {
  ++p.reads;
  ++g_reads;
  if (p.mode == "read_error") return 7;
  if (p.mode == "read_throws") throw std::runtime_error("probe: read exploded");
  if (p.mode == "slow") {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(p.spin_us);
    while (std::chrono::steady_clock::now() < until) {
    }
  }
  return TELEOP_DRIVER_OK;
}

}  // namespace

extern "C" {

uint32_t teleop_driver_abi_version(void) { return PROBE_ABI_VERSION; }
long probe_calls(void) { return g_reads; }

void* teleop_haptic_create(const char* config_yaml, double, teleop_haptic_info* info, char* error, size_t error_size) {
  info->renders_force = 0;
  return create(config_yaml, error, error_size);
}

#ifndef PROBE_OMIT_READ
int teleop_haptic_read(void* driver, double t, teleop_haptic_reading* out) {
  Probe& p = *static_cast<Probe*>(driver);
  const int rc = common_read(p);
  out->p_MH[0] = t;
  out->p_MH[1] = 2 * t;
  out->p_MH[2] = 3 * t;
  if (p.mode == "frozen") {
    out->p_MH[0] = 0.01;
    out->p_MH[1] = out->p_MH[2] = 0.0;
  }
  if (p.mode == "nan_pose") out->q_MH[0] = std::nan("");
  if (p.mode == "not_ok") out->ok = 0;
  if (p.reads == 1) out->button = TELEOP_BUTTON_ARM;
  return rc;
}
#endif

int teleop_haptic_write(void* driver, double, const double*) {
  return static_cast<Probe*>(driver)->mode == "write_error" ? 1 : TELEOP_DRIVER_OK;
}

void teleop_haptic_destroy(void* driver) { delete static_cast<Probe*>(driver); }

void* teleop_platform_create(const char* config_yaml, double, char* error, size_t error_size) {
  return create(config_yaml, error, error_size);
}

#ifndef PROBE_OMIT_READ
int teleop_platform_read(void* driver, double t, teleop_platform_reading* out) {
  Probe& p = *static_cast<Probe*>(driver);
  const int rc = common_read(p);
  out->p_WS[2] = t;
  out->wrench_ext_S[0] = -2.0 * t;
  out->in_contact = 1;
  if (p.mode == "not_ok") out->ok = 0;
  return rc;
}
#endif

static teleop_platform_command g_last_command;
int teleop_platform_write(void* driver, double, const teleop_platform_command* command) {
  g_last_command = *command;
  return static_cast<Probe*>(driver)->mode == "write_error" ? 1 : TELEOP_DRIVER_OK;
}
const teleop_platform_command* probe_last_command(void) { return &g_last_command; }

void teleop_platform_destroy(void* driver) { delete static_cast<Probe*>(driver); }

}  // extern "C"
