// The stability sweep (tests/stability, lockstep) on the MuJoCo vehicle: max stable round
// trip per tip stiffness (5/10/25/50 kN/m) with 10 % loss, every realism part on, the
// deployed delay-scaled method, judged by the suite's own criteria (stability::evaluate).
// The suite's point overrides plus the MuJoCo overlay with the suite's wall as a structure
// (x_W = 0.7 m, mu 0.3; the analytic wall's 5 N s/m viscous friction has no MuJoCo term).
// The run loop mirrors stability::run_point, with the vehicle layers added.
//   mujoco_stability_sweep [method]     (default: scaled)

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lockstep_host.hpp"
#include "stability_suite.hpp"

namespace teleop {
namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The shipped overlay, model paths absolute, the suite's wall as the structure.
std::pair<std::string, std::string> mujoco_layer() {
  const char* env = std::getenv("TELEOP_SOURCE_DIR");
  const std::string src = env ? env : TELEOP_MUJOCO_SWEEP_SOURCE_DIR;
  std::string text = read(src + "/deploy/config/vehicle_mujoco.yaml");
  const std::string wall = (std::filesystem::temp_directory_path() / "teleop_mujoco_sweep_wall.xml").string();
  std::ofstream(wall) << "<mujoco><worldbody><geom type=\"plane\" pos=\"0.7 0 1.5\" zaxis=\"-1 0 0\" size=\"1 1 0.01\""
                         " friction=\"0.3 0 0\"/></worldbody></mujoco>\n";
  for (const std::string key : {"vehicle_model: deploy/", "structure: deploy/mujoco/whiteboard.xml"}) {
    const std::string to = key[0] == 'v' ? "vehicle_model: " + src + "/deploy/" : "structure: " + wall;
    text.replace(text.find(key), key.size(), to);
  }
  return {"vehicle_mujoco.yaml", text};
}

stability::PointResult run(const sim::Scenario& scenario, const stability::Point& p) {
  service::LockstepOverrides o = stability::point_overrides(p);
  o.vehicle.push_back(mujoco_layer());
  o.vehicle.push_back({"point.yaml", "platform: {mujoco: {start: {p_W: [0.098, 0, 1.5]}, tip: {stiffness_N_per_m: " +
                                         config::format_number(p.wall_N_per_m) + "}}}\n"});
  service::LockstepHost runner(o, false);
  const auto n = static_cast<std::size_t>(std::llround(sim::total_duration_s(scenario) / runner.dt()));
  stability::Trace tr;
  tr.reserve(n);
  double t_arm = -1.0;
  while (tr.t.size() < n) {
    runner.step();
    service::LockstepSample x = runner.last_sample();
    if (t_arm < 0.0 && x.station_mode == msgs::Mode::kTrack) t_arm = x.t;
    if (t_arm < 0.0) continue;
    x.t -= t_arm;
    tr.add(x.t, -x.tau_ext_S[0], -x.tau_fb_ext_M[0], x.in_contact,
           x.pass_station_in_J + x.pass_station_out_J + x.pass_vehicle_in_J + x.pass_vehicle_out_J);
    tr.observed_min_J = std::min({tr.observed_min_J, x.pass_station_observed_J, x.pass_vehicle_observed_J});
    tr.max_drift_m = std::max(tr.max_drift_m, x.pass_drift_m);
    const station::DelayScalingState& delay = runner.station().last_output().delay;
    if (delay.has_estimate) tr.min_delay_scale = std::min(tr.min_delay_scale, delay.scale);
  }
  const service::LockstepSample& last = runner.last_sample();
  tr.final_drift_m = last.pass_drift_m;
  tr.energy_in_J = last.pass_station_in_J + last.pass_vehicle_in_J;
  tr.dissipated_J = last.pass_station_dissipated_J + last.pass_vehicle_dissipated_J;
  return stability::evaluate(p, tr);
}

}  // namespace
}  // namespace teleop

int main(int argc, char** argv) {
  using namespace teleop;
  try {
    const stability::Method m = stability::method(argc > 1 ? argv[1] : "scaled");
    const sim::Scenario scenario = sim::load_scenario(stability::scenario_path());
    std::printf("MuJoCo vehicle, everything on, %s, 10 %% loss:\n", m.name.c_str());
    for (const double k : {5000.0, 10000.0, 25000.0, 50000.0}) {
      std::vector<stability::PointResult> points;
      for (const double rtt : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}) {
        stability::Point p;
        p.rtt_s = rtt;
        p.link = stability::lossy();
        p.method = m;
        p.wall_N_per_m = k;
        points.push_back(run(scenario, p));
        const auto& r = points.back();
        std::printf("  k %5.0f kN/m rtt %.1f s: %s%s overshoot %.2f settle %.2f s crossings %d/%d contact %.3f f %.2f N\n",
                    k / 1000, rtt, r.stable ? "stable" : "UNSTABLE", r.stable ? "" : (" (" + r.why + ")").c_str(),
                    r.overshoot, r.settling_time_s, r.crossings_push, r.crossings_slide, r.contact_fraction_late,
                    r.f_late_mean_N);
      }
      std::printf("k %5.0f kN/m: max stable round trip %.1f s\n", k / 1000, stability::max_stable_rtt(points));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_stability_sweep: %s\n", e.what());
    return 2;
  }
  return 0;
}
