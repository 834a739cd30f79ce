#include "mujoco_plant.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "lockstep_host.hpp"

namespace teleop::stability {
namespace {

// The suite's wall as a MuJoCo structure, written once per process.
std::string wall_structure() {
  const std::string path = (std::filesystem::temp_directory_path() / "teleop_mujoco_sweep_wall.xml").string();
  std::ofstream out(path);
  out << "<mujoco><worldbody><geom type=\"plane\" pos=\"0.7 0 1.5\" zaxis=\"-1 0 0\" size=\"1 1 0.01\""
         " friction=\"0.3 0 0\"/></worldbody></mujoco>\n";
  if (!out) throw std::runtime_error(path + ": cannot write the sweep's wall");
  return path;
}

}  // namespace

Plant mujoco_plant() {
  Plant plant;
  plant.name = "MuJoCo vehicle, everything on";
  plant.vehicle_layers = [wall = wall_structure()](const Point& p) {
    return std::vector<std::pair<std::string, std::string>>{
        service::deployed_layer("vehicle_mujoco.yaml"),
        {"mujoco_point.yaml", "platform: {mujoco: {structure: " + wall + ", start: {p_W: [0.098, 0, 1.5]}, "
                              "tip: {stiffness_N_per_m: " + config::format_number(p.wall_N_per_m) + "}}}\n"}};
  };
  return plant;
}

}  // namespace teleop::stability
