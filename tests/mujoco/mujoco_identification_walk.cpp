// Where the MuJoCo vehicle's identified impedance departs from the configured one: the
// identification scenario (deploy/scenarios/identification.yaml) against
// identification_board.xml in lockstep (deterministic; 5 ms each way on the link), one row
// per realism part off, all off, the law's rotational inertia set to the vehicle's, and the
// tool made 100x lighter; each row's logs fitted by teleop-identify (in-process) against the
// row's configured values. A separate command, not a test (~6 min):
//   mujoco_identification_walk [--dir /tmp/mujoco-identification-walk]
// The lockstep loop is paced at 2x real time so the recorders' writer threads keep up on a
// loaded machine (at 10x, load 15, they dropped 0.1-1.4 % of the samples); drops are printed.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "devices/mujoco/mujoco_vehicle.hpp"
#include "lockstep_host.hpp"
#include "tool.hpp"

namespace teleop {
namespace {

using Layer = std::pair<std::string, std::string>;
namespace fs = std::filesystem;

std::string format(const math::Vec3& v) {
  return "[" + config::format_number(v[0]) + ", " + config::format_number(v[1]) + ", " + config::format_number(v[2]) + "]";
}

// omav.xml (no file references) with the rod's and the ball's masses divided by 100, in dir.
std::string light_tool_model(const std::string& omav, const std::string& dir) {
  std::ifstream in(omav);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  int replaced = 0;
  for (const std::string mass : {"mass=\"0.12\"", "mass=\"0.03\""}) {
    const auto at = text.find(mass);
    if (at == std::string::npos) continue;
    text.replace(at, mass.size(), mass == "mass=\"0.12\"" ? "mass=\"0.0012\"" : "mass=\"0.0003\"");
    ++replaced;
  }
  if (replaced != 2) throw std::runtime_error(omav + ": the rod's mass=\"0.12\" and the ball's mass=\"0.03\" not found");
  const std::string path = dir + "/omav_light_tool.xml";
  std::ofstream(path) << text;
  return path;
}

// The controller's plant model for a vehicle file: its mass and composite inertia at the CoM.
std::string plant_model_of(const std::string& vehicle_model, const std::string& structure) {
  devices::MujocoVehicleConfig c;
  c.vehicle_model = vehicle_model;
  c.structure = structure;
  c.start.p = math::Vec3(0, 0, 1.5);
  const devices::MujocoVehicle v(c);
  return "vehicle: {model: {mass_kg: " + config::format_number(v.mass_kg()) + ", inertia: " + format(v.inertia_diag_kgm2()) +
         "}}\n";
}

struct Row {
  std::string name;
  std::vector<Layer> vehicle;  // over the shipped overlay and the board
  std::string impedance;       // vehicle.impedance override ("" = deployed), also compared against
};

void run_row(const Row& row, const std::string& dir, const std::string& src, const std::vector<Layer>& base) {
  const std::string ve = dir + "/vehicle.mcap", cmp = dir + "/configured.yaml";
  {
    std::vector<Layer> vehicle = base;
    vehicle.insert(vehicle.end(), row.vehicle.begin(), row.vehicle.end());
    vehicle.push_back({"log.yaml", "vehicle: {log: " + ve + "}\n" + row.impedance});
    const Layer station{"run.yaml", "haptic: {simulated: {scenario: " + src +
                                        "/deploy/scenarios/identification.yaml}}\n"
                                        "link: {impair: {reference: {enabled: true, delay_s: 0.005, seed: 1519}}}\n"};
    service::LockstepHost h(service::LockstepOverrides{{station}, vehicle}, false);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 1; h.time() < 66.0 && !h.station().finished(static_cast<std::int64_t>(h.time() * 1e9)); ++k) {
      h.step();
      if (k % 100 == 0) std::this_thread::sleep_until(t0 + std::chrono::duration<double>(h.time() / 2.0));  // 2x real time
    }
    std::printf("  %s\n  vehicle %s\n", row.name.c_str(), h.vehicle().recording_status().c_str());
  }
  // The configured values compared against: the deployed configs plus the row's impedance.
  std::ofstream(cmp) << (row.impedance.empty() ? "{}\n" : row.impedance);
  std::vector<std::string> args = {ve, "--quiet", "--compare", service::deployed_config_path("vehicle")};
  if (!row.impedance.empty()) args.insert(args.end(), {"--compare", cmp});
  std::ostringstream out, err;
  const int rc = identify_tool::run_tool(args, out, err);
  std::printf("%s  (teleop-identify exit %d%s)\n", out.str().c_str(), rc, err.str().empty() ? "" : (": " + err.str()).c_str());
  std::fflush(stdout);
}

int run(const std::string& dir) {
  const std::string src = fs::path(service::deployed_config_path("vehicle")).parent_path().parent_path().parent_path();
  const std::string board = src + "/deploy/mujoco/identification_board.xml";
  const std::vector<Layer> base = {service::deployed_layer("vehicle_mujoco.yaml"),
                                   {"link.yaml", "link: {impair: {feedback: {enabled: true, delay_s: 0.005, seed: 65261},"
                                                 " vehicle_state: {enabled: true, delay_s: 0.005, seed: 357998}}}\n"},
                                   {"board.yaml", "platform: {mujoco: {structure: " + board + "}}\n"}};
  const Layer lag_off{"lag.yaml", "platform: {mujoco: {motor: {lag: false}}}\n"};
  const Layer limits_off{"limits.yaml", "platform: {mujoco: {motor: {thrust_max_N: 1000}, servo: {slew_limit: false, torque_max_Nm: 100}}}\n"};
  const Layer estimator_off{"estimator.yaml", "platform: {mujoco: {estimator: {enabled: false}}}\n"};
  const Layer noise_off{"noise.yaml", "platform: {mujoco: {estimator: {pose_noise_m: 0, pose_noise_rad: 0, gyro_noise_radps: 0,"
                                      " accel_noise_mps2: 0}, ft_sensor: {noise_force_N: 0, noise_torque_Nm: 0}}}\n"};
  fs::create_directories(dir);
  const std::string omav = src + "/deploy/mujoco/omav.xml", light = light_tool_model(omav, dir);
  const Layer light_tool{"light_tool.yaml", plant_model_of(light, board) + "platform: {mujoco: {vehicle_model: " + light + "}}\n"};
  std::printf("plant models: shipped %s  light tool %s", plant_model_of(omav, board).c_str(), light_tool.second.c_str());
  devices::MujocoVehicleConfig c;
  c.vehicle_model = omav;
  c.structure = board;
  c.start.p = math::Vec3(0, 0, 1.5);
  const math::Vec3 J = devices::MujocoVehicle(c).inertia_diag_kgm2();
  const std::string m_true = "vehicle: {impedance: {M: [4.5, 4.5, 4.5, " + config::format_number(J[0]) + ", " +
                             config::format_number(J[1]) + ", " + config::format_number(J[2]) + "]}}\n";
  const std::vector<Row> rows = {
      {"everything on", {}, ""},
      {"motor lag off", {lag_off}, ""},
      {"servo and thrust limits off", {limits_off}, ""},
      {"estimator off (the core reads the true state)", {estimator_off}, ""},
      {"sensor noise off", {noise_off}, ""},
      {"all off", {lag_off, limits_off, estimator_off, noise_off}, ""},
      {"all off, the law's rotational M_v = the vehicle's inertia", {lag_off, limits_off, estimator_off, noise_off}, m_true},
      {"all off, the tool 100x lighter (rod 1.2 g, ball 0.3 g)", {lag_off, limits_off, estimator_off, noise_off, light_tool}, ""},
      {"everything on, the tool 100x lighter", {light_tool}, ""},
  };
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::string row_dir = dir + "/" + std::to_string(k);
    fs::create_directories(row_dir);
    run_row(rows[k], row_dir, src, base);
  }
  return 0;
}

}  // namespace
}  // namespace teleop

int main(int argc, char** argv) {
  std::string dir = "/tmp/mujoco-identification-walk";
  if (argc == 3 && std::string(argv[1]) == "--dir") dir = argv[2];
  else if (argc != 1) {
    std::fprintf(stderr, "usage: mujoco_identification_walk [--dir DIR]\n");
    return 2;
  }
  try {
    return teleop::run(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_identification_walk: %s\n", e.what());
    return 2;
  }
}
