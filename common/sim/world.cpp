#include "sim/world.hpp"

#include <cmath>

namespace teleop::sim {
World read_world(const config::Map& m) {
  World w;
  w.source = m.display_name();
  math::Vec4 q(1, 0, 0, 0);
  config::read(m, w, [&](auto& v, World& world) { fields(v, world, q); });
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
