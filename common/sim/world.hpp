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

#include "config/fields.hpp"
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

// `start`: the pose at t = 0, p_W [m] and q_WS [w, x, y, z] (absent: level). Shared by every
// simulated platform. `q` holds the quaternion while loading.
template <class V>
void start_pose_fields(V& v, math::SE3& X_WS, math::Vec4& q) {
  namespace rule = config::rule;
  v("p_W", X_WS.p, "m", rule::required(), "CoM position in W");
  v("q_WS", q, "", rule::unit_norm("quaternion [w, x, y, z]"), "orientation of S in W");
  v.apply([&] { X_WS.R = math::quat_from_wxyz(q).toRotationMatrix(); });
}

template <class V>
void fields(V& v, World& w, math::Vec4& q) {
  namespace rule = config::rule;
  v("name", w.name, "", rule::required(), "shown in logs and the live view");
  v.section("wall", "a planar wall with friction (absent: free flight)", [&](auto& s) {
    WallParams& p = w.wall.emplace();
    s("normal_W", p.normal_W, "", rule::required() & rule::unit_norm("vector"), "points out of the wall, in W");
    s("point_W", p.point_W, "m", rule::required(), "a point on the wall surface, in W");
    s("stiffness_N_per_m", p.stiffness_N_per_m, "N/m", rule::required() & rule::positive(), "penalty stiffness along the normal");
    s("damping_Ns_per_m", p.damping_Ns_per_m, "N s/m", rule::required() & rule::non_negative(), "penalty damping along the normal");
    s("mu_coulomb", p.mu_coulomb, "-", rule::required() & rule::non_negative(), "Coulomb friction coefficient");
    s("viscous_Ns_per_m", p.viscous_Ns_per_m, "N s/m", rule::required() & rule::non_negative(), "viscous friction along the wall");
    s("slip_speed_eps_mps", p.slip_speed_eps_mps, "m/s", rule::positive(), "below this slip speed friction is smoothed");
  });
  v.required_section("tool", "the rod the vehicle carries", [&](auto& s) {
    s("r_ST_S", w.tool.r_ST_S, "m", rule::required(), "tool tip relative to the CoM, in S");
    s("r_SF_S", w.tool.r_SF_S, "m", rule::required(), "F/T sensor origin, in S");
  });
  v.required_section("start", "where the vehicle starts", [&](auto& s) { start_pose_fields(s, w.start.X_WS, q); });
}

// Reads a world from `m` (a whole file, or an inline section). Throws config::ConfigError.
World read_world(const config::Map& m);
World load_world(const std::string& path);

}  // namespace teleop::sim
