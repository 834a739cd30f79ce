#include "devices/plugin/driver_library.hpp"

#include <dlfcn.h>
#include <sys/stat.h>
#include <teleop/driver_abi.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace teleop::devices {

bool names_a_file(const std::string& path) { return !path.empty(); }

PluginConfig load_plugin_config(const config::Map& device, const std::optional<config::Map>& section) {
  if (!section) {
    device.fail("plugin", "(absent)", "is required with backend 'plugin' (path: <driver.so>)");
  }
  const config::Map& m = *section;
  PluginConfig c;
  config::read(m, c, [](auto& v, PluginConfig& p) { fields(v, p); });
  c.config_yaml = m.yaml_text(kDriverConfigKey);
  return c;
}

DriverLibrary::DriverLibrary(std::string device, std::string config_file, std::string path)
    : label_(std::move(device) + " (" + std::move(config_file) + ", plugin " + path + ")"), path_(std::move(path)) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) fail(std::string("cannot open the plugin file: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail("the plugin path is not a regular file");
  // RTLD_NOW: an unresolved symbol fails here, at start-up, not in the 1 kHz loop. RTLD_LOCAL:
  // two plugins may export the same names.
  handle_ = {::dlopen(path_.c_str(), RTLD_NOW | RTLD_LOCAL), ::dlclose};
  if (!handle_) fail(std::string("not a loadable shared library: ") + ::dlerror());
  const auto version = symbol<uint32_t()>("teleop_driver_abi_version")();
  if (version != TELEOP_DRIVER_ABI_VERSION) {
    fail("ABI version " + std::to_string(version) + ", this host speaks " + std::to_string(TELEOP_DRIVER_ABI_VERSION) +
         " (rebuild the plugin against this release's <teleop/driver_abi.h>)");
  }
}

DriverLibrary::~DriverLibrary() = default;

void* DriverLibrary::lookup(const char* name) const {
  ::dlerror();
  void* s = ::dlsym(handle_.get(), name);
  if (!s) fail(std::string("missing symbol '") + name + "' (is it a teleop driver of this kind, exported extern \"C\"?)");
  return s;
}

void DriverLibrary::fail(const std::string& cause) const { throw DeviceError(label_ + ": " + cause); }

std::vector<std::pair<std::string, double>> GuardedCalls::figures() const {
  return {{"read_us_p50", read_.percentile_us(0.5)},    {"read_us_p99.9", read_.percentile_us(0.999)},
          {"write_us_p50", write_.percentile_us(0.5)},  {"write_us_p99.9", write_.percentile_us(0.999)},
          {"calls_over_budget", static_cast<double>(read_.overruns() + write_.overruns())},
          {"failed_calls", static_cast<double>(failed_)}, {"faulted", faulted() ? 1.0 : 0.0}};
}

std::vector<config::FieldDoc> plugin_keys(const std::string& prefix) {
  PluginConfig c;
  auto rows = config::document(prefix, [&](auto& v) { fields(v, c); });
  rows.push_back({prefix + kDriverConfigKey, "section", "", "", "", "the driver's own config, passed through as YAML text"});
  return rows;
}

}  // namespace teleop::devices
