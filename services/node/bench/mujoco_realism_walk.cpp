// The validation ladder walked one realism part at a time on the MuJoCo vehicle, and the tip
// stiffness swept with everything on, in lockstep (5 ms each way on the link): push-and-slide
// 0.1 m ahead of the tip (10 N, slide up 20-25 s, down 25-30 s), figures per row.
//   mujoco_realism_walk     (the models and configs from TELEOP_SOURCE_DIR or the tree it was built from)

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "devices/mujoco/mujoco_vehicle.hpp"
#include "lockstep_host.hpp"

namespace teleop::service {
namespace {

using Layer = std::pair<std::string, std::string>;

const char* kStation = R"(
haptic:
  simulated:
    operator: {model: perfect, seed: 1}
    scenario:
      name: walk_push_slide
      duration_s: 30
      intents:
        - {start_s: 1, end_s: 20, kind: push, axis: 0, value: 10, ramp_s: 0.5}
        - {start_s: 20, end_s: 25, kind: push, direction: [1, 0, 1, 0, 0, 0], value: 10, ramp_s: 0.3}
        - {start_s: 25, end_s: 30, kind: push, direction: [1, 0, -1, 0, 0, 0], value: 10, ramp_s: 0.3}
rate_control: {w_max: 0}
link: {impair: {reference: {enabled: true, delay_s: 0.005, seed: 1519}}}
)";
const char* kDelays = "link: {impair: {feedback: {enabled: true, delay_s: 0.005, seed: 65261},"
                      " vehicle_state: {enabled: true, delay_s: 0.005, seed: 357998}}}\n";

struct Row {
  double f_push, tau_up, tau_down, contact, f_max;
};

Row measure(const LockstepHost& h) {
  const auto& tr = h.trace();
  double ta = 0;
  for (const auto& r : tr)
    if (r.station_mode == msgs::Mode::kTrack) { ta = r.t; break; }
  const auto mean = [&](double t0, double t1, auto f) {
    double s = 0;
    int n = 0;
    for (const auto& r : tr)
      if (r.t >= ta + t0 && r.t < ta + t1) s += f(r), ++n;
    return n ? s / n : NAN;
  };
  Row row{};
  row.f_push = mean(17.0, 19.5, [](const LockstepSample& s) { return s.wrench_ext_S[0]; });
  row.tau_up = mean(21.0, 25.0, [](const LockstepSample& s) { return s.tau_fb_ext_M[4]; });
  row.tau_down = mean(26.0, 30.0, [](const LockstepSample& s) { return s.tau_fb_ext_M[4]; });
  row.contact = mean(3.0, 30.0, [](const LockstepSample& s) { return s.in_contact ? 1.0 : 0.0; });
  for (const auto& r : tr) row.f_max = std::max(row.f_max, std::abs(r.wrench_ext_S[0]));
  return row;
}

void run_row(const char* name, const std::vector<Layer>& vehicle) {
  LockstepHost h(LockstepOverrides{{{"walk.yaml", kStation}}, vehicle});
  h.run(60.0);
  const Row r = measure(h);
  const VehicleSummary v = h.vehicle_summary();
  const auto* mj = dynamic_cast<const devices::MujocoVehicle*>(&h.vehicle().platform());
  const devices::MujocoCounters c = mj ? mj->counters() : devices::MujocoCounters{};
  std::printf("%-28s f_push %7.3f N  tau_y up %6.3f down %6.3f N m  pitch %5.2f deg  contact %.3f  max|f| %6.2f N  "
              "saturated %6llu  slew-limited %6llu  faults %llu\n",
              name, r.f_push, r.tau_up, r.tau_down, v.max_pitch_in_contact_deg, r.contact, r.f_max,
              static_cast<unsigned long long>(c.allocation_saturated), static_cast<unsigned long long>(c.servo_slew_limited),
              static_cast<unsigned long long>(c.sim_faults));
}

int run() {
  const std::string wall = (std::filesystem::temp_directory_path() / "teleop_walk_wall.xml").string();
  std::ofstream(wall) << "<mujoco><worldbody><geom type=\"plane\" pos=\"0.7 0 1.5\" zaxis=\"-1 0 0\" size=\"1 1 0.01\""
                         " friction=\"0.4 0 0\"/></worldbody></mujoco>\n";
  const Layer base = deployed_layer("vehicle_mujoco.yaml");
  const Layer structure{"wall.yaml", "platform: {mujoco: {structure: " + wall + "}}\n"};
  const Layer delays{"delays.yaml", kDelays};
  const auto layer = [](const std::string& lag, const std::string& slew, const std::string& est, const std::string& noise) {
    return Layer{"walk.yaml", "platform:\n  mujoco:\n    motor: {lag: " + lag + ", thrust_max_N: " +
                                  (slew == "true" ? "20.8" : "1000") + "}\n    servo: {slew_limit: " + slew +
                                  ", torque_max_Nm: " + (slew == "true" ? "1.4" : "100") + "}\n    estimator: {enabled: " +
                                  est + (noise == "true" ? "" : ", pose_noise_m: 0, pose_noise_rad: 0, gyro_noise_radps: 0, accel_noise_mps2: 0") +
                                  "}\n    ft_sensor: {noise_force_N: " + (noise == "true" ? "0.05" : "0") +
                                  ", noise_torque_Nm: " + (noise == "true" ? "0.005" : "0") + "}\n"};
  };
  const std::string world = "    world: {name: walk, wall: {normal_W: [-1, 0, 0], point_W: [0.7, 0, 0], stiffness_N_per_m: 2000,"
                            " damping_Ns_per_m: 30, mu_coulomb: 0.4, viscous_Ns_per_m: 0},"
                            " tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}, start: {p_W: [0, 0, 1.5]}}\n";
  std::printf("analytic plants (wall 2000 N/m, 30 N s/m, mu 0.4, no viscous friction):\n");
  run_row("ideal_impedance", {delays, {"analytic.yaml", "platform:\n  simulated:\n" + world}});
  run_row("rigid_body", {delays, {"analytic.yaml", "vehicle: {model: {inertia: [0.0908, 0.1236, 0.2057]}}\nplatform:\n  simulated:\n"
                                                   "    plant: {model: rigid_body, wrench_max: [1000, 1000, 1000, 100, 100, 100]}\n" + world}});
  std::printf("MuJoCo ladder (tip 2000 N/m, 30 N s/m, mu 0.4):\n");
  run_row("realism off", {delays, base, structure, layer("false", "false", "false", "false")});
  run_row("+ motor lag 12.5 ms", {delays, base, structure, layer("true", "false", "false", "false")});
  run_row("+ servo slew/torque, thrust", {delays, base, structure, layer("true", "true", "false", "false")});
  run_row("+ estimator (no noise)", {delays, base, structure, layer("true", "true", "true", "false")});
  run_row("+ sensor noise (all on)", {delays, base, structure, layer("true", "true", "true", "true")});
  std::printf("tip stiffness, everything on:\n");
  for (const int k : {5000, 10000, 25000, 50000}) {
    const Layer tip{"tip.yaml", "platform: {mujoco: {tip: {stiffness_N_per_m: " + std::to_string(k) + "}}}\n"};
    run_row(("k = " + std::to_string(k / 1000) + " kN/m").c_str(), {delays, base, structure, tip});
  }
  return 0;
}

}  // namespace
}  // namespace teleop::service

int main() {
  try {
    return teleop::service::run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_realism_walk: %s\n", e.what());
    return 2;
  }
}
