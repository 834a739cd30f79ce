#include "dds_sweep.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "dds_point.hpp"
#include "sweep_args.hpp"

namespace teleop::stability {

int run_dds_sweep(const std::vector<std::string>& args, const Plant& plant) {
  std::vector<double> walls = {5000, 10000, 25000, 50000}, rtts = {0, 0.5, 1.0, 1.5, 2.0};
  Method m = method("scaled");
  std::string dir = "/tmp/stability-dds-sweep";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (i + 1 >= args.size()) throw std::invalid_argument(a + ": needs a value (see tests/stability/dds_sweep.hpp)");
    const std::string& v = args[++i];
    if (a == "--stiffness") walls = args::numbers(a, v);
    else if (a == "--rtts") rtts = args::numbers(a, v);
    else if (a == "--method") m = method(v);
    else if (a == "--dir") dir = v;
    else throw std::invalid_argument("unknown argument '" + a + "' (see tests/stability/dds_sweep.hpp)");
  }
  const DdsPair pairs[] = {{"fastdds", "fastdds", 203}, {"cyclonedds", "cyclonedds", 203},
                           {"fastdds", "cyclonedds", 203}, {"cyclonedds", "fastdds", 203}};
  const sim::Scenario scenario = sim::load_scenario(scenario_path());
  std::printf("plant: %s, method %s, 10 %% loss\n", plant.name.c_str(), m.name.c_str());
  std::printf("%6s %7s %-22s %-16s %9s %8s %5s %7s %7s | %-10s %9s %8s\n", "K_wall", "rtt_ms", "station/vehicle",
              "over DDS", "overshoot", "settle_s", "x", "f_N", "transp", "lockstep", "overshoot", "settle_s");
  int unstable = 0, k = 0;
  for (const double wall : walls)
    for (const double rtt : rtts) {
      const DdsPair& pair = pairs[k++ % 4];
      Point p{rtt, lossy(), m, wall};
      p.plant = plant;
      const std::string point_dir = dir + "/" + std::to_string(k);
      std::filesystem::create_directories(point_dir);
      const DdsPointRun run = run_point_over_dds(p, pair, point_dir);
      const PointResult& r = run.result;
      const PointResult l = run_point(scenario, p);
      const std::string vendors = pair.station_vendor + "/" + pair.vehicle_vendor;
      std::string verdict = run.station_rc != 0 ? "station rc " + std::to_string(run.station_rc)
                                                : (r.stable ? "stable" : r.why);
      if (run.disturbed()) verdict += " (re-armed)";
      std::printf("%6.0f %7.0f %-22s %-16s %9.3f %8.2f %2d/%-2d %7.2f %7.4f | %-10s %9.3f %8.2f\n", wall, rtt * 1e3,
                  vendors.c_str(), verdict.c_str(), r.overshoot, r.settling_time_s, r.crossings_push, r.crossings_slide,
                  r.f_late_mean_N, r.transparency_error, l.stable ? "stable" : l.why.c_str(), l.overshoot,
                  l.settling_time_s);
      std::fflush(stdout);
      unstable += r.stable ? 0 : 1;
    }
  std::printf("%d of %d points not stable over DDS (files in %s)\n", unstable, k, dir.c_str());
  return unstable == 0 ? 0 : 1;
}

}  // namespace teleop::stability
