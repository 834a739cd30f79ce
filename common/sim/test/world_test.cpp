// The vehicle's world file (sim/world.hpp): strict, every error names the file and the key.
#include "sim/world.hpp"

#include <gtest/gtest.h>

namespace teleop::sim {
namespace {

const char* kWorld = R"(
name: board
wall: {normal_W: [-1, 0, 0], point_W: [1.2, 0, 0], stiffness_N_per_m: 2500,
       damping_Ns_per_m: 20, mu_coulomb: 0.3, viscous_Ns_per_m: 4}
tool: {r_ST_S: [0.5, 0, 0], r_SF_S: [0.15, 0, 0]}
start: {p_W: [0, 0, 1.5], q_WS: [1, 0, 0, 0]}
)";

World parse(const std::string& text) {
  const config::Map m = config::Map::from_string(text, "board.yaml");
  World w = read_world(m);
  m.finish();
  return w;
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

TEST(World, ReadsWallToolAndStart) {
  const World w = parse(kWorld);
  ASSERT_TRUE(w.wall.has_value());
  EXPECT_EQ(w.wall->normal_W, math::Vec3(-1, 0, 0));
  EXPECT_DOUBLE_EQ(w.wall->stiffness_N_per_m, 2500.0);
  EXPECT_DOUBLE_EQ(w.wall->mu_coulomb, 0.3);
  EXPECT_EQ(w.tool.r_ST_S, math::Vec3(0.5, 0, 0));
  EXPECT_EQ(w.start.X_WS.p, math::Vec3(0, 0, 1.5));
  // No wall: free flight.
  EXPECT_FALSE(parse("name: free\ntool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}\nstart: {p_W: [0, 0, 1]}\n")
                   .wall.has_value());
}

TEST(World, BadValuesAreNamed) {
  EXPECT_EQ(error_of(replace(kWorld, "normal_W: [-1, 0, 0]", "normal_W: [-1, 1, 0]")),
            "board.yaml: 'wall.normal_W' = 1.4142135623730951 must be a unit vector (norm shown)");
  EXPECT_EQ(error_of(replace(kWorld, "mu_coulomb: 0.3, ", "")), "board.yaml: missing required key 'wall.mu_coulomb'");
  EXPECT_EQ(error_of(replace(kWorld, "mu_coulomb: 0.3", "mu_coulomb: -0.3")),
            "board.yaml: 'wall.mu_coulomb' = -0.3 must be >= 0");
  EXPECT_EQ(error_of(replace(kWorld, "q_WS: [1, 0, 0, 0]", "q_WS: [1, 1, 0, 0]")),
            "board.yaml: 'start.q_WS' = 1.4142135623730951 must be a unit quaternion [w, x, y, z] (norm shown)");
  EXPECT_EQ(error_of(replace(kWorld, "wall:", "wal:")), "board.yaml: unknown key 'wal' (did you mean 'wall'?)");
}

TEST(World, MissingFileIsNamed) {
  try {
    load_world("/nonexistent/world.yaml");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/world.yaml: cannot open config file");
  }
}

}  // namespace
}  // namespace teleop::sim
