#include "stability_suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace teleop::stability {

LinkCondition clean() { return LinkCondition{"clean", 0.0, 0.0}; }
LinkCondition jittery() { return LinkCondition{"jitter", 0.010, 0.0}; }
LinkCondition lossy() { return LinkCondition{"loss10", 0.0, 0.10}; }

namespace {

// One stream's `link.impair.<stream>` section.
std::string impair(const std::string& stream, double delay_s, const LinkCondition& c, std::uint64_t seed) {
  std::string s = stream + ": {enabled: true, delay_s: " + config::format_number(delay_s) +
                  ", seed: " + std::to_string(seed);
  if (c.jitter_a_s > 0.0) s += ", jitter: {kind: uniform, a: " + config::format_number(c.jitter_a_s) + "}";
  if (c.loss_p > 0.0) s += ", loss: {kind: bernoulli, p: " + config::format_number(c.loss_p) + "}";
  return s + "}";
}

// Crossings of the mean +- h (a Schmitt trigger) of x over [i0, i1).
int crossings(const std::vector<double>& x, std::size_t i0, std::size_t i1, double h) {
  if (i1 <= i0) return 0;
  double mean = 0.0;
  for (std::size_t i = i0; i < i1; ++i) mean += x[i];
  mean /= static_cast<double>(i1 - i0);
  int n = 0;
  int side = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const int s = x[i] > mean + h ? 1 : (x[i] < mean - h ? -1 : 0);
    if (s != 0 && s != side) {
      if (side != 0) ++n;
      side = s;
    }
  }
  return n;
}

}  // namespace

service::LockstepOverrides point_overrides(double rtt_s, const LinkCondition& c, bool stabilizer,
                                           std::uint64_t seed) {
  const double one_way = 0.5 * rtt_s;
  const std::string mode = stabilizer ? "control" : "observe";
  const std::string station =
      "station: {passivity: {mode: " + mode + "}}\n"
      "rate_control: {w_max: 0}\n"  // the subject is the contact loop along x, not the wrist
      "haptic: {simulated: {scenario: " + scenario_path() + ", operator: {model: perfect, seed: " +
      std::to_string(seed) + "}}}\n"
      "link: {impair: {" + impair("reference", one_way, c, 0x5EF) + "}}\n";
  const std::string vehicle =
      "vehicle: {passivity: {mode: " + mode + "}}\n"
      "platform: {simulated: {world: " + world_path() + ", ft_sensor: {seed: " + std::to_string(seed * 7919 + 2) + "}}}\n"
      "link: {impair: {" + impair("feedback", one_way, c, 0xFEED) + ", " + impair("vehicle_state", one_way, c, 0x57A7E) +
      "}}\n";
  return {{{"stability_point.yaml", station}}, {{"stability_point.yaml", vehicle}}};
}

PointResult run_point(const sim::Scenario& scenario, double rtt_s, const LinkCondition& c,
                      bool stabilizer, const SuiteSettings& s,
                      std::vector<std::pair<double, double>>* f_trace) {
  service::LockstepHost runner(point_overrides(rtt_s, c, stabilizer), false);
  const std::size_t n = static_cast<std::size_t>(std::llround(sim::total_duration_s(scenario) / runner.dt()));
  std::vector<double> fx(n, 0.0), energy(n, 0.0);
  std::vector<unsigned char> contact(n, 0);
  if (f_trace) f_trace->reserve(f_trace->size() + n);
  PointResult r;
  r.rtt_s = rtt_s;
  r.condition = c.name;
  r.stabilizer = stabilizer;
  double t_contact = -1.0;
  double f_max = 0.0;
  double w_min = 0.0;
  const double dt = runner.dt();
  double t_arm = -1.0;  // scenario time 0: the first arming
  for (std::size_t i = 0; i < n;) {
    runner.step();
    service::LockstepSample x = runner.last_sample();
    if (t_arm < 0.0 && x.station_mode == msgs::Mode::kTrack) t_arm = x.t;
    if (t_arm < 0.0) continue;
    x.t -= t_arm;
    const double f = -x.tau_ext_S[0];  // the wall pushes along -x_S: push force > 0
    fx[i] = f;
    contact[i] = x.in_contact ? 1 : 0;
    energy[i] = x.pass_station_in_J + x.pass_station_out_J + x.pass_vehicle_in_J +
                x.pass_vehicle_out_J;
    if (x.in_contact && t_contact < 0.0) t_contact = x.t;
    if (x.t < s.push_end_s) f_max = std::max(f_max, std::abs(f));
    w_min = std::min({w_min, x.pass_station_observed_J, x.pass_vehicle_observed_J});
    r.max_drift_m = std::max(r.max_drift_m, x.pass_drift_m);
    if (f_trace) f_trace->emplace_back(x.t, f);
    ++i;
  }
  const service::LockstepSample& last = runner.last_sample();
  r.final_drift_m = last.pass_drift_m;
  r.energy_in_J = last.pass_station_in_J + last.pass_vehicle_in_J;
  r.dissipated_J = last.pass_station_dissipated_J + last.pass_vehicle_dissipated_J;
  r.observed_min_J = w_min;
  r.overshoot = (f_max - s.push_N) / s.push_N;

  auto index = [&](double t) {
    return std::min(n, static_cast<std::size_t>(std::max(0.0, std::llround(t / dt) * 1.0)));
  };
  const std::size_t push_end = index(s.push_end_s);
  const std::size_t push_win = index(s.push_end_s - s.osc_window_s);
  const std::size_t slide_win = index(dt * static_cast<double>(n) - s.osc_window_s);
  if (t_contact >= 0.0) {
    const double band = s.settle_band * s.push_N;
    double last_out = t_contact;
    for (std::size_t i = index(t_contact); i < push_end; ++i) {
      if (std::abs(fx[i] - s.push_N) > band) last_out = static_cast<double>(i) * dt;
    }
    // Settled only if it stayed in the band for the whole late window.
    if (last_out < dt * static_cast<double>(push_win)) r.settling_time_s = last_out - t_contact;
  }
  const double h = s.osc_hysteresis * s.push_N;
  r.crossings_push = crossings(fx, push_win, push_end, h);
  r.crossings_slide = crossings(fx, slide_win, n, h);
  double contact_sum = 0.0, f_sum = 0.0;
  for (std::size_t i = push_win; i < push_end; ++i) {
    contact_sum += contact[i];
    f_sum += std::abs(fx[i]);
  }
  const double m = static_cast<double>(std::max<std::size_t>(1, push_end - push_win));
  r.contact_fraction_late = contact_sum / m;
  r.f_late_mean_N = f_sum / m;
  // Steady push only: sliding against friction draws energy through the link legitimately.
  r.late_energy_J = push_end > push_win ? energy[push_end - 1] - energy[push_win] : 0.0;

  if (t_contact < 0.0) {
    r.why = "no contact";
  } else if (r.crossings_push > s.osc_max_crossings) {
    r.why = "oscillating (push)";
  } else if (r.crossings_slide > s.osc_max_crossings) {
    r.why = "oscillating (slide)";
  } else if (r.contact_fraction_late < 1.0) {
    r.why = "contact lost";
  } else if (!(r.overshoot < s.overshoot_max)) {
    r.why = "overshoot";
  } else if (r.settling_time_s < 0.0) {
    r.why = "not settled";
  } else if (r.late_energy_J > s.late_energy_max_J) {
    r.why = "energy flowing";
  }
  r.stable = r.why.empty();
  return r;
}

double max_stable_rtt(const std::vector<PointResult>& sorted_points) {
  double best = -1.0;
  for (const PointResult& p : sorted_points) {
    if (!p.stable) break;
    best = p.rtt_s;
  }
  return best;
}

namespace {
std::string source_dir() {
  const char* src = std::getenv("TELEOP_SOURCE_DIR");
  return src ? src : TELEOP_STABILITY_SOURCE_DIR;
}
}  // namespace

std::string scenario_path() { return source_dir() + "/tests/stability/push_slide_stiff_wall.yaml"; }
std::string world_path() { return source_dir() + "/tests/stability/push_slide_stiff_wall.world.yaml"; }

}  // namespace teleop::stability
