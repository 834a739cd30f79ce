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

template <class Device>
std::unique_ptr<Device> make(const std::vector<Backend<Device>>& backends, const config::Map& section,
                             const BackendContext& ctx) {
  const std::string name =
      config::one_of(section, "backend", section.get<std::string>("backend", "simulated"), names(backends));
  std::unique_ptr<Device> device;
  for (const auto& b : backends) {
    if (b.name == name) device = b.make(section, section.optional_child(b.name), ctx);
    else section.ignore(b.name);
  }
  return device;
}

}  // namespace teleop::devices::detail
