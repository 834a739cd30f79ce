#pragma once
// The simulated vehicle's world: the structure it touches (a planar wall with friction), the
// tool it carries and where it starts. Part of the vehicle's configuration
// (`platform.simulated.world: <file>`, deploy/worlds/*.yaml), never of the operator's
// scenario. Loaded strictly (config::Map): every error names the file, the key, the value
// and the rule.
//
//   name: whiteboard
//   wall: {normal_W: [-1, 0, 0], point_W: [1, 0, 1.5], stiffness_N_per_m: 2000,
//          damping_Ns_per_m: 30, mu_coulomb: 0.3, viscous_Ns_per_m: 5}   # absent: free flight
//   tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}                      # [m] in S
//   start: {p_W: [0, 0, 1.5], q_WS: [1, 0, 0, 0]}                          # [m], [w, x, y, z]

#include <optional>
#include <string>

#include "config/yaml_map.hpp"
#include "sim/contact.hpp"
#include "sim/omav.hpp"

namespace teleop::sim {

struct World {
  std::string name;
  std::string source;  // the file it came from
  std::optional<WallParams> wall;
  ToolParams tool;
  OmavState start;  // pose only; velocities zero
};

// Reads a world from `m` (a whole file, or an inline section). Throws config::ConfigError.
World read_world(const config::Map& m);
World load_world(const std::string& path);

}  // namespace teleop::sim
