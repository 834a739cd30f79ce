#include "sim/world.hpp"

#include <cmath>

namespace teleop::sim {
namespace {

template <int N>
Eigen::Matrix<double, N, 1> vec(const config::Map& m, const std::string& key) {
  const auto v = m.required_vector(key, N);
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
}

template <int N>
Eigen::Matrix<double, N, 1> unit(const config::Map& m, const std::string& key, const std::string& what) {
  const Eigen::Matrix<double, N, 1> v = vec<N>(m, key);
  m.check(key, std::abs(v.norm() - 1.0) <= 1e-6, v.norm(), "must be a unit " + what + " (norm shown)");
  return v.normalized();
}

WallParams read_wall(const config::Map& w) {
  WallParams p;
  p.normal_W = unit<3>(w, "normal_W", "vector");
  p.point_W = vec<3>(w, "point_W");
  p.stiffness_N_per_m = config::positive(w, "stiffness_N_per_m", w.required<double>("stiffness_N_per_m"));
  p.damping_Ns_per_m = config::non_negative(w, "damping_Ns_per_m", w.required<double>("damping_Ns_per_m"));
  p.mu_coulomb = config::non_negative(w, "mu_coulomb", w.required<double>("mu_coulomb"));
  p.viscous_Ns_per_m = config::non_negative(w, "viscous_Ns_per_m", w.required<double>("viscous_Ns_per_m"));
  p.slip_speed_eps_mps =
      config::positive(w, "slip_speed_eps_mps", w.get<double>("slip_speed_eps_mps", p.slip_speed_eps_mps));
  return p;
}

}  // namespace

World read_world(const config::Map& m) {
  World w;
  w.source = m.display_name();
  w.name = m.required<std::string>("name");
  if (const auto wall = m.optional_child("wall")) w.wall = read_wall(*wall);
  const config::Map tool = m.child("tool");
  w.tool.r_ST_S = vec<3>(tool, "r_ST_S");
  w.tool.r_SF_S = vec<3>(tool, "r_SF_S");
  const config::Map start = m.child("start");
  w.start.X_WS.p = vec<3>(start, "p_W");
  if (start.has("q_WS")) {
    const math::Vec4 q = unit<4>(start, "q_WS", "quaternion [w, x, y, z]");
    w.start.X_WS.R = math::quat_from_wxyz(q).toRotationMatrix();
  }
  return w;
}

World load_world(const std::string& path) {
  const config::Map m = config::Map::load_file(path);
  World w = read_world(m);
  m.finish();
  w.source = path;
  return w;
}

}  // namespace teleop::sim
