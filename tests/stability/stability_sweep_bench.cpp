// Wall time of the lockstep stability sweep: 21 round-trip delays (0..2 s) x the 20 s
// push-and-slide on the 25 kN/m wall with 10 % loss, once per method. Target: each sweep
// < 10 s (the full sweep, stability_sweep, runs 48 of them).

#include <chrono>
#include <cstdio>

#include "sim/scenario.hpp"
#include "stability_suite.hpp"

int main() {
  using namespace teleop::stability;
  const teleop::sim::Scenario s = teleop::sim::load_scenario(scenario_path());
  const int points = 21;
  for (const Method& m : methods()) {
    const auto t0 = std::chrono::steady_clock::now();
    int stable = 0;
    for (int k = 0; k < points; ++k) stable += run_point(s, Point{2.0 * k / (points - 1), lossy(), m, 25000}).stable;
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("sweep 25 kN/m loss10 %-11s: %d points x %.0f s simulated in %.2f s wall (%.0fx real time), "
                "%d stable\n",
                m.name.c_str(), points, teleop::sim::total_duration_s(s), secs,
                points * teleop::sim::total_duration_s(s) / secs, stable);
  }
  return 0;
}
