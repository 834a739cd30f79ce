#include "stability_suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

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

std::vector<Method> methods() {
  return {{"paper", false, false}, {"tdpa", true, false}, {"scaled", false, true}, {"scaled+tdpa", true, true}};
}

Method method(const std::string& name) {
  std::string names;
  for (const Method& m : methods()) {
    if (m.name == name) return m;
    names += (names.empty() ? "" : ", ") + m.name;
  }
  throw std::invalid_argument("method '" + name + "' is not one of " + names);
}

NamedOverrides named_overrides() {
  return {{"station.passivity.mode", "rate_control.w_max", "rate_control.delay_scaling.enabled",
           "rate_control.delay_scaling.reference_rtt_s",
           "haptic.simulated.scenario", "haptic.simulated.operator", "link.impair.reference"},
          {"vehicle.passivity.mode", "platform.simulated.world", "platform.simulated.ft_sensor.seed",
           "link.impair.feedback", "link.impair.vehicle_state"}};
}

namespace {

// The suite's world inline, with the wall stiffness of the point. The world file keeps one
// flow mapping per top-level key, so its lines joined are one flow mapping.
std::string world_inline(double wall_N_per_m) {
  std::ifstream in(world_path());
  if (!in) throw std::runtime_error(world_path() + ": cannot open");
  std::string line, out;
  int stiffness_keys = 0;
  const std::string key = "stiffness_N_per_m: ";
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (const auto at = line.find(key); at != std::string::npos) {
      const auto end = line.find_first_of(",}", at);
      line = line.substr(0, at + key.size()) + config::format_number(wall_N_per_m) + line.substr(end);
      ++stiffness_keys;
    }
    out += (out.empty() ? "" : ", ") + line;
  }
  if (stiffness_keys != 1) throw std::runtime_error(world_path() + ": expected one wall '" + key + "'");
  return "{" + out + "}";
}

}  // namespace

service::LockstepOverrides point_overrides(const Point& p) {
  const double one_way = 0.5 * p.rtt_s;
  const std::string mode = p.method.tdpa ? "control" : "observe";
  const std::string station =
      "station: {passivity: {mode: " + mode + "}}\n"
      "rate_control: {w_max: 0, "  // the subject is the contact loop along x, not the wrist
      "delay_scaling: {enabled: " + (p.method.delay_scaling ? "true" : "false") +
      (p.reference_rtt_s > 0.0 ? ", reference_rtt_s: " + config::format_number(p.reference_rtt_s) : "") + "}}\n"
      "haptic: {simulated: {scenario: " + scenario_path() + ", operator: {model: perfect, seed: " +
      std::to_string(p.seed) + "}}}\n"
      "link: {impair: {" + impair("reference", one_way, p.link, 0x5EF) + "}}\n";
  const std::string vehicle =
      "vehicle: {passivity: {mode: " + mode + "}}\n"
      "platform: {simulated: {world: " + world_inline(p.wall_N_per_m) + ", ft_sensor: {seed: " +
      std::to_string(p.seed * 7919 + 2) + "}}}\n"
      "link: {impair: {" + impair("feedback", one_way, p.link, 0xFEED) + ", " +
      impair("vehicle_state", one_way, p.link, 0x57A7E) + "}}\n";
  service::LockstepOverrides o{{{"stability_point.yaml", station}}, {{"stability_point.yaml", vehicle}}};
  if (p.plant.vehicle_layers)
    for (auto& layer : p.plant.vehicle_layers(p)) o.vehicle.push_back(std::move(layer));
  return o;
}

namespace {

// The first failed criterion, "" when stable (the order is the README's).
std::string verdict(const PointResult& r, bool contact, const SuiteSettings& s) {
  if (!contact) return "no contact";
  if (r.crossings_push > s.osc_max_crossings) return "oscillating (push)";
  if (r.crossings_slide > s.osc_max_crossings) return "oscillating (slide)";
  if (r.contact_fraction_late < 1.0) return "contact lost";
  if (!(r.overshoot < s.overshoot_max)) return "overshoot";
  if (r.settling_time_s < 0.0) return "not settled";
  if (r.late_energy_J > s.late_energy_max_J) return "energy flowing";
  return "";
}

// Means over the late push window [i0, i1): contact fraction, |f|, |rendered f|.
void late_window(const Trace& tr, std::size_t i0, std::size_t i1, PointResult& r) {
  double contact_sum = 0.0, f_sum = 0.0, rendered_sum = 0.0;
  for (std::size_t i = i0; i < i1; ++i) {
    contact_sum += tr.in_contact[i];
    f_sum += std::abs(tr.f_x[i]);
    rendered_sum += std::abs(tr.f_rendered_x[i]);
  }
  const double m = static_cast<double>(std::max<std::size_t>(1, i1 - i0));
  r.contact_fraction_late = contact_sum / m;
  r.f_late_mean_N = f_sum / m;
  r.f_rendered_late_mean_N = rendered_sum / m;
  r.transparency_error =
      r.f_late_mean_N > 0.0 ? std::abs(r.f_rendered_late_mean_N - r.f_late_mean_N) / r.f_late_mean_N : 1.0;
  // Steady push only: sliding against friction draws energy through the link legitimately.
  r.late_energy_J = i1 > i0 ? tr.energy_J[i1 - 1] - tr.energy_J[i0] : 0.0;
}

}  // namespace

PointResult evaluate(const Point& p, const Trace& tr, const SuiteSettings& s) {
  PointResult r;
  r.point = p;
  r.observed_min_J = tr.observed_min_J;
  r.max_drift_m = tr.max_drift_m;
  r.final_drift_m = tr.final_drift_m;
  r.energy_in_J = tr.energy_in_J;
  r.dissipated_J = tr.dissipated_J;
  r.min_delay_scale = tr.min_delay_scale;
  const std::size_t n = tr.t.size();
  auto index = [&](double t) { return static_cast<std::size_t>(std::lower_bound(tr.t.begin(), tr.t.end(), t) - tr.t.begin()); };
  const std::size_t push_end = index(s.push_end_s);
  const std::size_t push_win = index(s.push_end_s - s.osc_window_s);
  const double dt = n > 1 ? (tr.t.back() - tr.t.front()) / static_cast<double>(n - 1) : 1e-3;
  const std::size_t slide_win = n > 0 ? index(tr.t.back() + dt - s.osc_window_s) : 0;

  const auto first_contact = std::find(tr.in_contact.begin(), tr.in_contact.end(), 1);
  const bool contact = first_contact != tr.in_contact.end();
  const std::size_t i_contact = static_cast<std::size_t>(first_contact - tr.in_contact.begin());
  double f_max = 0.0;
  for (std::size_t i = 0; i < push_end; ++i) f_max = std::max(f_max, std::abs(tr.f_x[i]));
  r.overshoot = (f_max - s.push_N) / s.push_N;
  if (contact) {
    double last_out = tr.t[i_contact];
    for (std::size_t i = i_contact; i < push_end; ++i)
      if (std::abs(tr.f_x[i] - s.push_N) > s.settle_band * s.push_N) last_out = tr.t[i];
    // Settled only if it stayed in the band for the whole late window.
    if (push_win < n && last_out < tr.t[push_win]) r.settling_time_s = last_out - tr.t[i_contact];
  }
  const double h = s.osc_hysteresis * s.push_N;
  r.crossings_push = crossings(tr.f_x, push_win, push_end, h);
  r.crossings_slide = crossings(tr.f_x, slide_win, n, h);
  late_window(tr, push_win, push_end, r);
  r.why = verdict(r, contact, s);
  r.stable = r.why.empty();
  return r;
}

void Trace::add(double t_s, double f, double f_rendered, bool contact, double energy) {
  t.push_back(t_s);
  f_x.push_back(f);
  f_rendered_x.push_back(f_rendered);
  in_contact.push_back(contact ? 1 : 0);
  energy_J.push_back(energy);
}

PointResult run_point(const sim::Scenario& scenario, const Point& p, const SuiteSettings& s,
                      std::vector<std::pair<double, double>>* f_trace) {
  service::LockstepHost runner(point_overrides(p), false);
  const std::size_t n = static_cast<std::size_t>(std::llround(sim::total_duration_s(scenario) / runner.dt()));
  Trace tr;
  tr.reserve(n);
  if (f_trace) f_trace->reserve(f_trace->size() + n);
  double t_arm = -1.0;  // scenario time 0: the first arming
  while (tr.t.size() < n) {
    runner.step();
    service::LockstepSample x = runner.last_sample();
    if (t_arm < 0.0 && x.station_mode == msgs::Mode::kTrack) t_arm = x.t;
    if (t_arm < 0.0) continue;
    x.t -= t_arm;
    const double f = -x.wrench_ext_S[0];  // the wall pushes along -x_S: push force > 0
    tr.add(x.t, f, -x.tau_fb_ext_M[0], x.in_contact,
           x.pass_station_in_J + x.pass_station_out_J + x.pass_vehicle_in_J + x.pass_vehicle_out_J);
    tr.observed_min_J = std::min({tr.observed_min_J, x.pass_station_observed_J, x.pass_vehicle_observed_J});
    tr.max_drift_m = std::max(tr.max_drift_m, x.pass_drift_m);
    const station::DelayScalingState& delay = runner.station().last_output().delay;
    if (delay.has_estimate) tr.min_delay_scale = std::min(tr.min_delay_scale, delay.scale);
    if (f_trace) f_trace->emplace_back(x.t, f);
  }
  const service::LockstepSample& last = runner.last_sample();
  tr.final_drift_m = last.pass_drift_m;
  tr.energy_in_J = last.pass_station_in_J + last.pass_vehicle_in_J;
  tr.dissipated_J = last.pass_station_dissipated_J + last.pass_vehicle_dissipated_J;
  return evaluate(p, tr, s);
}

double max_stable_rtt(const std::vector<PointResult>& sorted_points) {
  double best = -1.0;
  for (const PointResult& p : sorted_points) {
    if (!p.stable) break;
    best = p.point.rtt_s;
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
