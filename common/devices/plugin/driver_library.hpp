#pragma once
// A driver plugin loaded with dlopen (ABI: <teleop/driver_abi.h>) and the part of its config
// both adapters share. Every error is a DeviceError naming the device, the config file, the
// plugin file and the cause.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/fields.hpp"
#include "config/yaml_map.hpp"
#include "devices/plugin/call_timer.hpp"
#include "devices/registry.hpp"

namespace teleop::devices {

struct PluginConfig {
  std::string path;           // the .so
  double call_budget_us = 200;  // per read()/write() call [us]
  int overrun_limit = 3;      // consecutive calls over budget that fault the device
  std::string config_yaml;    // `config:` subtree, passed through as YAML text ("" if absent)
};

bool names_a_file(const std::string& path);  // not empty
inline constexpr const char* kDriverConfigKey = "config";

// The keys of `<haptic|platform>.plugin` (config/fields.hpp) beside `config`, the driver's own
// subtree passed through as YAML text.
template <class V>
void fields(V& v, PluginConfig& c) {
  namespace rule = config::rule;
  v("path", c.path, "", rule::required() & rule::text(names_a_file, "the path of the driver's shared library"), "the driver .so");
  v("call_budget_us", c.call_budget_us, "us", rule::positive(), "per read()/write() call");
  v("overrun_limit", c.overrun_limit, "", rule::positive(), "consecutive calls over budget that fault the device");
}

// Strict load of `<haptic|platform>.plugin`; the section is required (it names the file).
PluginConfig load_plugin_config(const config::Map& device, const std::optional<config::Map>& section);
std::vector<config::FieldDoc> plugin_keys(const std::string& prefix);

class DriverLibrary {
 public:
  // `device`: "haptic device 'plugin'" or "vehicle platform 'plugin'"; `config_file` the file
  // that selected it. Checks the file, dlopen()s it and checks the ABI version.
  DriverLibrary(std::string device, std::string config_file, std::string path);
  ~DriverLibrary();
  DriverLibrary(const DriverLibrary&) = delete;
  DriverLibrary& operator=(const DriverLibrary&) = delete;

  // A required symbol, cast to its function type.
  template <class Function>
  Function* symbol(const char* name) const {
    return reinterpret_cast<Function*>(lookup(name));
  }
  // Runs the plugin's create() (`call`, which may write a message into `error`); a NULL
  // result or an escaping exception is a DeviceError carrying the plugin's message.
  template <class Create>
  void* create(Create&& call, char* error, std::size_t error_size) const {
    void* driver = nullptr;
    try {
      driver = call();
    } catch (const std::exception& e) {
      fail(std::string("create() threw: ") + e.what());
    } catch (...) {
      fail("create() threw");
    }
    error[error_size - 1] = '\0';
    if (!driver) fail(std::string("create() failed: ") + (error[0] ? error : "(the plugin gave no message)"));
    return driver;
  }
  // "<device> (<config file>, plugin <path>)": the prefix of every message about this plugin.
  const std::string& label() const { return label_; }
  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& cause) const;

 private:
  void* lookup(const char* name) const;

  std::string label_;
  std::string path_;
  std::unique_ptr<void, int (*)(void*)> handle_{nullptr, nullptr};
};

// A plugin's read()/write() calls from the 1 kHz thread: each timed against the budget, an
// error code or an escaping exception counted as a failed call, and none made once the budget
// rule has faulted the device.
class GuardedCalls {
 public:
  explicit GuardedCalls(const PluginConfig& config)
      : read_(config.call_budget_us, config.overrun_limit), write_(config.call_budget_us, config.overrun_limit) {}

  // True if the call ran and returned TELEOP_DRIVER_OK (0).
  template <class Call>
  bool read(Call&& call) { return run(read_, call); }
  template <class Call>
  bool write(Call&& call) {
    write_failed_ = !run(write_, call);
    return !write_failed_;
  }
  // A failed write() makes the next reading not ok: the command did not reach the device.
  bool last_write_failed() const { return write_failed_; }
  bool faulted() const { return read_.faulted() || write_.faulted(); }
  // read/write p50 and p99.9 [us], calls over budget, failed calls, faulted (0/1).
  std::vector<std::pair<std::string, double>> figures() const;

 private:
  template <class Call>
  bool run(CallTimer& timer, Call& call) {
    if (faulted()) return false;
    bool ok = false;
    try {
      ok = timer.time(call) == 0;
    } catch (...) {  // a C++ plugin's exception must not unwind the 1 kHz thread
    }
    if (!ok) ++failed_;
    return ok;
  }

  CallTimer read_;
  CallTimer write_;
  bool write_failed_ = false;
  std::uint64_t failed_ = 0;  // error codes and exceptions
};

// One driver instance of a loaded plugin of one kind ("haptic" or "platform"): the library, its
// teleop_<kind>_{read,write,destroy} symbols, the handle its create() returned (destroyed with
// this object) and the guarded calls. Reading / Command are the ABI's structs of that kind.
template <class Reading, class Command>
class PluginDriver {
 public:
  PluginDriver(std::string device, const std::string& kind, const PluginConfig& config, const std::string& config_file)
      : library(std::move(device), config_file, config.path),
        calls(config),
        read_(library.symbol<int(void*, double, Reading*)>(("teleop_" + kind + "_read").c_str())),
        write_(library.symbol<int(void*, double, const Command*)>(("teleop_" + kind + "_write").c_str())),
        destroy_(library.symbol<void(void*)>(("teleop_" + kind + "_destroy").c_str())) {}
  ~PluginDriver() {
    try {
      if (driver_) destroy_(driver_);
    } catch (...) {  // at exit: nothing left to protect, but no unwinding out of a destructor
    }
  }
  PluginDriver(const PluginDriver&) = delete;
  PluginDriver& operator=(const PluginDriver&) = delete;

  // `call` runs the plugin's create() (see DriverLibrary::create).
  template <class Create>
  void create(Create&& call, char* error, std::size_t error_size) {
    driver_ = library.create(call, error, error_size);
  }
  bool read(double t, Reading* out) { return calls.read([&] { return read_(driver_, t, out); }); }
  bool write(double t, const Command* in) { return calls.write([&] { return write_(driver_, t, in); }); }

  DriverLibrary library;
  GuardedCalls calls;

 private:
  int (*read_)(void*, double, Reading*);
  int (*write_)(void*, double, const Command*);
  void (*destroy_)(void*);
  void* driver_ = nullptr;
};

}  // namespace teleop::devices
