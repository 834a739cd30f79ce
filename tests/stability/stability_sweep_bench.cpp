// Wall time of the lockstep stability sweep: 31 round-trip delays x the 20 s push-and-slide,
// once per link condition, stabilizer on (the slower path). Target: each sweep < 10 s.

#include <chrono>
#include <cstdio>

#include "sim/scenario.hpp"
#include "stability_suite.hpp"

int main() {
  using namespace teleop::stability;
  const teleop::sim::Scenario s = teleop::sim::load_scenario(scenario_path());
  const int points = 31;
  for (const LinkCondition& c : {clean(), jittery(), lossy()}) {
    for (const bool pc : {false, true}) {
      const auto t0 = std::chrono::steady_clock::now();
      int stable = 0;
      for (int k = 0; k < points; ++k) stable += run_point(s, 1.0 * k / (points - 1), c, pc).stable;
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("sweep %-6s pc %-3s: %d points x %.0f s simulated in %.2f s wall (%.0fx real "
                  "time), %d stable\n",
                  c.name.c_str(), pc ? "on" : "off", points, teleop::sim::total_duration_s(s),
                  secs, points * teleop::sim::total_duration_s(s) / secs, stable);
    }
  }
  return 0;
}
