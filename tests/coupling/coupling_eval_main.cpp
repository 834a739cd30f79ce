// coupling_eval: the decoupling evaluation in lockstep. For every method, seeds x trials of
// the omnidirectional scenario (single-axis holds, paper Fig. 4) and of the diagonal one
// (multi-axis intents), with the paper-like coupled operator. Prints the table and writes
// CSVs for plot_coupling.py.
//   coupling_eval [--seeds N] [--trials N] [--out DIR] [--perfect] [--trace PREFIX]

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#include "coupling_eval.hpp"

using namespace teleop;
using namespace teleop::coupling_eval;

int main(int argc, char** argv) {
  int seeds = 5;
  int trials = 5;
  std::string out_dir = ".";
  bool perfect = false;
  std::string trace;  // per-step CSV of the first omnidirectional run of each method
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (a == "--trials" && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (a == "--trace" && i + 1 < argc) {
      trace = argv[++i];
    } else if (a == "--perfect") {
      perfect = true;
    } else {
      std::fprintf(stderr, "coupling_eval: unknown argument '%s' (see the header of %s)\n",
                   a.c_str(), __FILE__);
      return 2;
    }
  }
  if (seeds < 1 || trials < 1) {
    std::fprintf(stderr, "coupling_eval: --seeds and --trials must be >= 1\n");
    return 2;
  }
  const sim::Scenario omni = load("deploy/scenarios/omnidirectional.yaml");
  const sim::Scenario diag = load("deploy/scenarios/diagonal.yaml");
  std::ofstream seg_csv(out_dir + "/coupling_segments.csv");
  std::ofstream dir_csv(out_dir + "/coupling_directions.csv");
  if (!seg_csv || !dir_csv) {
    std::fprintf(stderr, "coupling_eval: cannot write CSVs into '%s'\n", out_dir.c_str());
    return 1;
  }
  seg_csv << "method,seed,axis,t_start,ratio_all,ratio_same,ratio_cross,on_mean,time_to_speed\n";
  dir_csv << "method,seed,trial,intent,angle_deg,speed_fraction\n";
  static const char* kAxes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

  // What every run changes of the deployed configs (this one: the plain method).
  service::print_overrides(stdout, overrides(load("deploy/scenarios/omnidirectional.yaml"), Method::kPlain, {}));
  std::printf("coupling_eval: %s operator, %d seeds x %d trials, time to speed = first reach of "
              "%.0f %% of the intended command\n",
              perfect ? "perfect" : "paper-like", seeds, trials, 100 * kSpeedFraction);
  std::printf("%-17s %-6s %-15s %-15s %-15s %-15s\n", "method", "axis", "off_all", "off_same",
              "off_cross", "t_speed[s]");
  double plain_mean = -1.0;
  for (Method m : kAllMethods) {
    std::vector<RunResult> omni_runs;
    std::vector<RunResult> diag_runs;
    for (int seed = 1; seed <= seeds; ++seed) {
      RunOptions o;
      o.operator_model = perfect ? "perfect" : "paper_like";
      o.seed = static_cast<std::uint64_t>(seed);
      o.trials = trials;
      if (!trace.empty() && seed == 1) o.trace_csv = trace + "_" + name(m) + ".csv";
      omni_runs.push_back(run(omni, m, o));
      o.trace_csv.clear();
      diag_runs.push_back(run(diag, m, o));
      for (const auto& s : omni_runs.back().segments) {
        seg_csv << name(m) << ',' << seed << ',' << s.axis << ',' << s.t_start << ','
                << s.ratio_all << ',' << s.ratio_same << ',' << s.ratio_cross << ','
                << s.on_mean << ',' << s.time_to_speed << '\n';
      }
      for (const auto& d : diag_runs.back().directions) {
        dir_csv << name(m) << ',' << seed << ',' << d.trial << ',' << d.intent << ','
                << d.angle_deg << ',' << d.speed_fraction << '\n';
      }
    }
    const station::CouplingSummary sum = summarise(omni_runs);
    for (int a = 0; a < 6; ++a) {
      const station::AxisCouplingStats& s = sum.axis(a);
      std::printf("%-17s %-6s %.4f+-%.4f   %.4f+-%.4f   %.4f+-%.4f   %.3f+-%.3f (%u/%u)\n",
                  name(m), kAxes[a], s.ratio_all_mean, s.ratio_all_std, s.ratio_same_mean,
                  s.ratio_same_std, s.ratio_cross_mean, s.ratio_cross_std, s.time_to_speed_mean,
                  s.time_to_speed_std, s.timed_segments, s.segments);
    }
    const double mean = sum.mean_ratio_all();
    if (m == Method::kPlain) plain_mean = mean;
    std::printf("%-17s mean off_all %.4f (%.1fx less than plain); diagonal: angle mean %.2f max "
                "%.2f deg, speed along intent %.2f of the command\n",
                name(m), mean, mean > 0 ? plain_mean / mean : 0.0, mean_angle_deg(diag_runs),
                max_angle_deg(diag_runs), mean_speed_fraction(diag_runs));
    std::fflush(stdout);
  }
  return 0;
}
