// Stability sweep: round-trip delay 0..max (default 31 points, 0..1 s) x link condition
// (clean, jitter, 10 % loss) x stabilizer (off = observer only, on = observer + controller)
// on push-and-slide against a stiff wall, in lockstep. Prints one row per point and the
// maximum stable round-trip delay per condition, writes the CSV, and optionally the force
// traces of chosen delays for tests/stability/plot_stability.py.
//
//   stability_sweep [--points 31] [--max-rtt 1.0] [--csv sweep.csv]
//                   [--conditions clean,jitter,loss10] [--modes off,on]
//                   [--traces traces.csv --trace-rtts 0,0.1,0.3,0.5,1.0 --trace-condition loss10]

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "stability_suite.hpp"

namespace {

using teleop::stability::LinkCondition;
using teleop::stability::PointResult;

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

LinkCondition condition(const std::string& name) {
  if (name == "clean") return teleop::stability::clean();
  if (name == "jitter") return teleop::stability::jittery();
  if (name == "loss10") return teleop::stability::lossy();
  throw std::invalid_argument("--conditions: '" + name + "' is not one of clean, jitter, loss10");
}

double number(const char* flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(std::string(flag) + ": '" + v + "' is not a number");
}

int run(int argc, char** argv) {
  int points = 31;
  double max_rtt = 1.0;
  std::string csv_path, traces_path, trace_condition = "loss10";
  std::vector<std::string> conditions = {"clean", "jitter", "loss10"};
  std::vector<std::string> modes = {"off", "on"};
  std::vector<double> trace_rtts = {0.0, 0.1, 0.3, 0.5, 1.0};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--points") {
      points = static_cast<int>(number("--points", value()));
      if (points < 2) throw std::invalid_argument("--points: must be >= 2");
    } else if (a == "--max-rtt") {
      max_rtt = number("--max-rtt", value());
      if (!(max_rtt > 0.0)) throw std::invalid_argument("--max-rtt: must be > 0");
    } else if (a == "--csv") {
      csv_path = value();
    } else if (a == "--conditions") {
      conditions = split(value());
    } else if (a == "--modes") {
      modes = split(value());
      for (const auto& m : modes) {
        if (m != "off" && m != "on") throw std::invalid_argument("--modes: '" + m + "' is not off or on");
      }
    } else if (a == "--traces") {
      traces_path = value();
    } else if (a == "--trace-rtts") {
      trace_rtts.clear();
      for (const auto& v : split(value())) trace_rtts.push_back(number("--trace-rtts", v));
    } else if (a == "--trace-condition") {
      trace_condition = value();
      condition(trace_condition);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "' (see the header of stability_sweep.cpp)");
    }
  }
  for (const auto& c : conditions) condition(c);
  const teleop::sim::Scenario scenario =
      teleop::sim::load_scenario(teleop::stability::scenario_path());
  // What every point runs: the deployed configs, these keys overridden (this point: 500 ms, 10 % loss, on).
  teleop::service::print_overrides(stdout, teleop::stability::point_overrides(0.5, teleop::stability::lossy(), true));

  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) throw std::runtime_error(csv_path + ": cannot open for writing");
    csv << "rtt_s,condition,stabilizer,stable,why,overshoot,settling_time_s,crossings_push,"
           "crossings_slide,contact_fraction_late,f_late_mean_N,late_energy_J,observed_min_J,"
           "energy_in_J,dissipated_J,max_drift_m,final_drift_m\n";
  }
  std::printf("%-7s %-6s %-3s %-6s %-20s %9s %8s %5s %5s %9s %10s %10s %9s\n", "rtt_ms", "link",
              "pc", "stable", "why", "overshoot", "settle_s", "xpush", "xslid", "lateE_J",
              "minW_J", "dissip_J", "drift_m");
  struct Summary {
    std::string condition, mode;
    double max_rtt;
    double seconds;
  };
  std::vector<Summary> summaries;
  const auto t_all = std::chrono::steady_clock::now();
  for (const auto& cname : conditions) {
    const LinkCondition c = condition(cname);
    for (const auto& mode : modes) {
      const bool pc = mode == "on";
      std::vector<PointResult> results;
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < points; ++k) {
        const double rtt = max_rtt * k / (points - 1);
        const PointResult r = teleop::stability::run_point(scenario, rtt, c, pc);
        results.push_back(r);
        std::printf("%7.1f %-6s %-3s %-6s %-20s %9.3f %8.2f %5d %5d %9.3f %10.3f %10.3f %9.4f\n",
                    rtt * 1e3, cname.c_str(), mode.c_str(), r.stable ? "yes" : "no",
                    r.stable ? "-" : r.why.c_str(), r.overshoot, r.settling_time_s,
                    r.crossings_push, r.crossings_slide, r.late_energy_J, r.observed_min_J,
                    r.dissipated_J, r.max_drift_m);
        if (csv) {
          csv << rtt << ',' << cname << ',' << (pc ? 1 : 0) << ',' << (r.stable ? 1 : 0) << ','
              << (r.stable ? "" : r.why) << ',' << r.overshoot << ',' << r.settling_time_s << ','
              << r.crossings_push << ',' << r.crossings_slide << ',' << r.contact_fraction_late
              << ',' << r.f_late_mean_N << ',' << r.late_energy_J << ',' << r.observed_min_J
              << ',' << r.energy_in_J << ',' << r.dissipated_J << ',' << r.max_drift_m << ','
              << r.final_drift_m << '\n';
        }
      }
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      summaries.push_back({cname, mode, teleop::stability::max_stable_rtt(results), secs});
    }
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  std::printf("\nmaximum stable round-trip delay (every point up to it stable; sweep 0..%.0f ms, %d points)\n",
              max_rtt * 1e3, points);
  std::printf("%-8s %-11s %14s %12s\n", "link", "stabilizer", "max_stable_ms", "sweep_wall_s");
  for (const Summary& s : summaries) {
    std::printf("%-8s %-11s %14.1f %12.2f\n", s.condition.c_str(), s.mode.c_str(),
                s.max_rtt * 1e3, s.seconds);
  }
  std::printf("total wall time %.2f s for %zu x %d points x %.0f s simulated\n", total,
              summaries.size(), points, teleop::sim::total_duration_s(scenario));

  if (!traces_path.empty()) {
    std::ofstream tr(traces_path);
    if (!tr) throw std::runtime_error(traces_path + ": cannot open for writing");
    tr << "rtt_s,stabilizer,t,f_x\n";
    const LinkCondition c = condition(trace_condition);
    for (const double rtt : trace_rtts) {
      for (const bool pc : {false, true}) {
        std::vector<std::pair<double, double>> f;
        teleop::stability::run_point(scenario, rtt, c, pc, {}, &f);
        for (std::size_t i = 0; i < f.size(); i += 5) {  // 200 Hz is plenty for the figure
          tr << rtt << ',' << (pc ? 1 : 0) << ',' << f[i].first << ',' << f[i].second << '\n';
        }
      }
    }
    std::printf("force traces (%s) -> %s\n", trace_condition.c_str(), traces_path.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stability_sweep: %s\n", e.what());
    return 2;
  }
}
