// Stability sweep: round-trip delay 0..max (default 21 points, 0..2 s) x wall stiffness
// (default 5, 10, 25, 50 kN/m) x link condition (clean, jitter, 10 % loss) x method (paper,
// tdpa, scaled, scaled+tdpa; stability_suite.hpp) on push-and-slide, in lockstep. Prints one
// row per point, the maximum stable round trip per (stiffness, method, link), the transparency
// (rendered vs contact force, late push window) at 0, 250 and 500 ms, writes the CSV and
// optionally the force traces of chosen delays for tests/stability/plot_stability.py.
//
//   stability_sweep [--points 21] [--max-rtt 2.0] [--csv sweep.csv]
//                   [--conditions clean,jitter,loss10] [--methods paper,tdpa,scaled,scaled+tdpa]
//                   [--stiffness 5000,10000,25000,50000] [--reference-rtt S (delay scaling's; tuning)]
//                   [--traces traces.csv --trace-rtts 0,0.5,1,2 --trace-condition loss10
//                    --trace-stiffness 25000]

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "stability_suite.hpp"
#include "sweep_args.hpp"

namespace {

using teleop::stability::LinkCondition;
using teleop::stability::Method;
using teleop::stability::Point;
using teleop::stability::PointResult;
using teleop::stability::args::number;
using teleop::stability::args::numbers;
using teleop::stability::args::split;

LinkCondition condition(const std::string& name) {
  if (name == "clean") return teleop::stability::clean();
  if (name == "jitter") return teleop::stability::jittery();
  if (name == "loss10") return teleop::stability::lossy();
  throw std::invalid_argument("--conditions: '" + name + "' is not one of clean, jitter, loss10");
}

struct Options {
  int points = 21;
  double max_rtt = 2.0;
  std::string csv_path, traces_path, trace_condition = "loss10";
  std::vector<std::string> conditions = {"clean", "jitter", "loss10"};
  std::vector<Method> methods = teleop::stability::methods();
  std::vector<double> stiffness = {5000, 10000, 25000, 50000};
  std::vector<double> trace_rtts = {0.0, 0.5, 1.0, 2.0};
  double trace_stiffness = 25000;
  double reference_rtt = 0.0;  // 0 = the deployed rate_control.delay_scaling.reference_rtt_s
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--points") {
      o.points = static_cast<int>(number("--points", value()));
      if (o.points < 2) throw std::invalid_argument("--points: must be >= 2");
    } else if (a == "--max-rtt") {
      o.max_rtt = number("--max-rtt", value());
      if (!(o.max_rtt > 0.0)) throw std::invalid_argument("--max-rtt: must be > 0");
    } else if (a == "--csv") {
      o.csv_path = value();
    } else if (a == "--conditions") {
      o.conditions = split(value());
    } else if (a == "--methods") {
      o.methods.clear();
      for (const auto& m : split(value())) o.methods.push_back(teleop::stability::method(m));
    } else if (a == "--stiffness") {
      o.stiffness = numbers("--stiffness", value());
    } else if (a == "--traces") {
      o.traces_path = value();
    } else if (a == "--trace-rtts") {
      o.trace_rtts = numbers("--trace-rtts", value());
    } else if (a == "--trace-condition") {
      o.trace_condition = value();
    } else if (a == "--reference-rtt") {
      o.reference_rtt = number("--reference-rtt", value());
      if (!(o.reference_rtt > 0.0)) throw std::invalid_argument("--reference-rtt: must be > 0");
    } else if (a == "--trace-stiffness") {
      o.trace_stiffness = number("--trace-stiffness", value());
    } else {
      throw std::invalid_argument("unknown argument '" + a + "' (see the header of stability_sweep.cpp)");
    }
  }
  for (const auto& c : o.conditions) condition(c);
  condition(o.trace_condition);
  for (const double k : o.stiffness)
    if (!(k > 0.0)) throw std::invalid_argument("--stiffness: every entry must be > 0");
  return o;
}

void print_row(const PointResult& r) {
  std::printf("%6.0f %7.1f %-6s %-11s %-6s %-20s %9.3f %8.2f %5d %5d %9.3f %10.3f %7.3f %7.3f\n",
              r.point.wall_N_per_m, r.point.rtt_s * 1e3, r.point.link.name.c_str(), r.point.method.name.c_str(),
              r.stable ? "yes" : "no", r.stable ? "-" : r.why.c_str(), r.overshoot, r.settling_time_s,
              r.crossings_push, r.crossings_slide, r.late_energy_J, r.observed_min_J, r.transparency_error,
              r.min_delay_scale);
}

void csv_row(std::ostream& csv, const PointResult& r) {
  csv << r.point.wall_N_per_m << ',' << r.point.rtt_s << ',' << r.point.link.name << ',' << r.point.method.name << ','
      << (r.stable ? 1 : 0) << ',' << (r.stable ? "" : r.why) << ',' << r.overshoot << ',' << r.settling_time_s << ','
      << r.crossings_push << ',' << r.crossings_slide << ',' << r.contact_fraction_late << ',' << r.f_late_mean_N
      << ',' << r.f_rendered_late_mean_N << ',' << r.transparency_error << ',' << r.late_energy_J << ','
      << r.observed_min_J << ',' << r.energy_in_J << ',' << r.dissipated_J << ',' << r.max_drift_m << ','
      << r.final_drift_m << ',' << r.min_delay_scale << '\n';
}

struct Summary {
  double stiffness;
  std::string method, condition;
  double max_rtt, seconds;
};

std::vector<Summary> sweep(const teleop::sim::Scenario& scenario, const Options& o, std::ostream* csv) {
  std::printf("%6s %7s %-6s %-11s %-6s %-20s %9s %8s %5s %5s %9s %10s %7s %7s\n", "K_wall", "rtt_ms", "link",
              "method", "stable", "why", "overshoot", "settle_s", "xpush", "xslid", "lateE_J", "minW_J", "transp",
              "scale");
  std::vector<Summary> out;
  for (const double k : o.stiffness)
    for (const Method& m : o.methods)
      for (const auto& cname : o.conditions) {
        std::vector<PointResult> results;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < o.points; ++i) {
          const Point p{o.max_rtt * i / (o.points - 1), condition(cname), m, k, 1, o.reference_rtt};
          results.push_back(teleop::stability::run_point(scenario, p));
          print_row(results.back());
          if (csv) csv_row(*csv, results.back());
        }
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        out.push_back({k, m.name, cname, teleop::stability::max_stable_rtt(results), secs});
      }
  return out;
}

// Rendered vs contact force in the late push window, at the round trips the issue names.
void print_transparency(const teleop::sim::Scenario& scenario, const Options& o) {
  std::printf("\ntransparency |rendered - contact| / contact, late push window, link loss10\n");
  std::printf("%6s %-11s %10s %10s %10s\n", "K_wall", "method", "0_ms", "250_ms", "500_ms");
  for (const double k : o.stiffness)
    for (const Method& m : o.methods) {
      std::printf("%6.0f %-11s", k, m.name.c_str());
      for (const double rtt : {0.0, 0.25, 0.5}) {
        const PointResult r = teleop::stability::run_point(scenario, Point{rtt, teleop::stability::lossy(), m, k});
        std::printf(" %10.4f", r.transparency_error);
      }
      std::printf("\n");
    }
}

void write_traces(const teleop::sim::Scenario& scenario, const Options& o) {
  std::ofstream tr(o.traces_path);
  if (!tr) throw std::runtime_error(o.traces_path + ": cannot open for writing");
  tr << "rtt_s,method,t,f_x\n";
  for (const double rtt : o.trace_rtts)
    for (const Method& m : o.methods) {
      std::vector<std::pair<double, double>> f;
      teleop::stability::run_point(scenario, Point{rtt, condition(o.trace_condition), m, o.trace_stiffness}, {}, &f);
      for (std::size_t i = 0; i < f.size(); i += 5)  // 200 Hz is plenty for the figure
        tr << rtt << ',' << m.name << ',' << f[i].first << ',' << f[i].second << '\n';
    }
  std::printf("force traces (%s, %.0f N/m) -> %s\n", o.trace_condition.c_str(), o.trace_stiffness,
              o.traces_path.c_str());
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const teleop::sim::Scenario scenario = teleop::sim::load_scenario(teleop::stability::scenario_path());
  // What every point runs: the deployed configs, these keys overridden (this point: 1 s, 10 % loss, scaled+tdpa).
  teleop::service::print_overrides(
      stdout, teleop::stability::point_overrides(
                  Point{1.0, teleop::stability::lossy(), teleop::stability::method("scaled+tdpa"), 25000}));
  std::ofstream csv;
  if (!o.csv_path.empty()) {
    csv.open(o.csv_path);
    if (!csv) throw std::runtime_error(o.csv_path + ": cannot open for writing");
    csv << "wall_N_per_m,rtt_s,condition,method,stable,why,overshoot,settling_time_s,crossings_push,"
           "crossings_slide,contact_fraction_late,f_late_mean_N,f_rendered_late_mean_N,transparency_error,"
           "late_energy_J,observed_min_J,energy_in_J,dissipated_J,max_drift_m,final_drift_m,min_delay_scale\n";
  }
  const auto t_all = std::chrono::steady_clock::now();
  const std::vector<Summary> summaries = sweep(scenario, o, csv ? &csv : nullptr);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  std::printf("\nmaximum stable round trip (every point up to it stable; sweep 0..%.0f ms, %d points)\n",
              o.max_rtt * 1e3, o.points);
  std::printf("%6s %-11s %-8s %14s %12s\n", "K_wall", "method", "link", "max_stable_ms", "sweep_wall_s");
  for (const Summary& s : summaries)
    std::printf("%6.0f %-11s %-8s %14.1f %12.2f\n", s.stiffness, s.method.c_str(), s.condition.c_str(),
                s.max_rtt * 1e3, s.seconds);
  std::printf("total wall time %.2f s for %zu sweeps x %d points x %.0f s simulated\n", total, summaries.size(),
              o.points, teleop::sim::total_duration_s(scenario));
  print_transparency(scenario, o);
  if (!o.traces_path.empty()) write_traces(scenario, o);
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
