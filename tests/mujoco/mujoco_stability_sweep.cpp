// The stability sweep (tests/stability, lockstep) on the MuJoCo vehicle (mujoco_plant.hpp):
// max stable round trip per tip stiffness (5/10/25/50 kN/m) with 10 % loss, every realism
// part on, the deployed delay-scaled method, run and judged by the suite (stability::run_point).
//   mujoco_stability_sweep [method]     (default: scaled)

#include <cstdio>

#include "mujoco_plant.hpp"

int main(int argc, char** argv) {
  using namespace teleop;
  try {
    const stability::Method m = stability::method(argc > 1 ? argv[1] : "scaled");
    const sim::Scenario scenario = sim::load_scenario(stability::scenario_path());
    const stability::Plant plant = stability::mujoco_plant();
    std::printf("%s, %s, 10 %% loss:\n", plant.name.c_str(), m.name.c_str());
    for (const double k : {5000.0, 10000.0, 25000.0, 50000.0}) {
      std::vector<stability::PointResult> points;
      for (const double rtt : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5}) {
        stability::Point p{rtt, stability::lossy(), m, k};
        p.plant = plant;
        points.push_back(stability::run_point(scenario, p));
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
