#pragma once
// Shared by the two registries (registry.cpp, platform_registry.cpp): picking a backend
// by name from a list. Private to teleop::devices.

#include <memory>
#include <string>
#include <vector>

#include "devices/registry.hpp"

namespace teleop::devices::detail {

template <class Device>
std::vector<std::string> names(const std::vector<Backend<Device>>& backends) {
  std::vector<std::string> out;
  for (const auto& b : backends) out.push_back(b.name);
  return out;
}

inline constexpr const char* kBackendKey = "backend";

// `backend` and each backend's keys under `<section>.<name>.`.
template <class Device>
std::vector<config::FieldDoc> keys(const std::vector<Backend<Device>>& backends, const std::string& section) {
  std::string choices;
  for (const auto& b : backends) choices += (choices.empty() ? "" : " \\| ") + b.name;
  std::vector<config::FieldDoc> rows = {
      {section + "." + kBackendKey, "choice", backends.front().name, "", "one of " + choices, "which device drives this side"}};
  for (const auto& b : backends) {
    rows.push_back({section + "." + b.name, "section", "", "", "", "backend " + b.name + ": " + b.what});
    for (auto& r : b.keys(section + "." + b.name + ".")) rows.push_back(std::move(r));
  }
  return rows;
}

template <class Device>
std::unique_ptr<Device> make(const std::vector<Backend<Device>>& backends, const config::Map& section,
                             const BackendContext& ctx) {
  const std::string name =
      config::one_of(section, kBackendKey, section.get<std::string>(kBackendKey, backends.front().name), names(backends));
  std::unique_ptr<Device> device;
  for (const auto& b : backends) {
    if (b.name == name) device = b.make(section, section.optional_child(b.name), ctx);
    else section.ignore(b.name);
  }
  return device;
}

}  // namespace teleop::devices::detail
