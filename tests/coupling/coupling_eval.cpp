#include "coupling_eval.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace teleop::coupling_eval {
namespace {

using math::Vec6;

bool multi_axis(const sim::Intent& in) {
  return (in.direction.array() != 0.0).count() > 1;
}

// What the intent asks of eq. (8)-(9): a held displacement [m; rad] times the gains, or a
// pushed wrench read through the recentering spring (the passive hand settles at F / K_rec).
Vec6 intended_command(const sim::Intent& in, const station::StationParams& p) {
  Vec6 target = in.target();
  if (in.kind == sim::IntentKind::kPush) target = target.cwiseQuotient(p.feedback.K_rec);
  target.head<3>() *= p.rate.v_max;
  target.tail<3>() *= p.rate.w_max;
  return target;
}

}  // namespace

const char* name(Method m) {
  switch (m) {
    case Method::kPlain: return "plain";
    case Method::kAdaptive: return "adaptive";
    case Method::kSnap: return "snap";
    case Method::kAdaptiveSnap: return "adaptive+snap";
    case Method::kLockTranslation: return "lock_translation";
  }
  return "?";
}

std::string decoupling_for(Method m) {
  const bool adaptive = m == Method::kAdaptive || m == Method::kAdaptiveSnap;
  const bool snap = m == Method::kSnap || m == Method::kAdaptiveSnap;
  const bool lock = m == Method::kLockTranslation;
  return std::string("decoupling: {adaptive: {enabled: ") + (adaptive ? "true" : "false") +
         "}, snap: {enabled: " + (snap ? "true" : "false") + "}, lock: {enabled: " + (lock ? "true" : "false") +
         ", initial: " + (lock ? "translation_only" : "free") + "}}\n";
}

NamedOverrides named_overrides() {
  return {{"haptic.simulated.scenario", "haptic.simulated.operator", "haptic.simulated.trials", "decoupling.",
           "link.impair.reference"},
          {"platform.simulated.world", "platform.simulated.ft_sensor.noise", "link.impair.feedback",
           "link.impair.vehicle_state"}};
}

service::LockstepOverrides overrides(const sim::Scenario& scenario, Method method, const RunOptions& opt) {
  std::string station = "haptic: {simulated: {scenario: " + scenario.source + ", operator: {model: " + opt.operator_model +
                        ", seed: " + std::to_string(opt.seed) + "}";
  if (opt.trials > 0) station += ", trials: " + std::to_string(opt.trials);
  station += "}}\nlink: {impair: {reference: {enabled: true, delay_s: 0.005}}}\n";
  // Free flight with a noiseless F/T sensor: the rendered sensor noise would otherwise move
  // the handle off-axis too; the subject here is the operator's coupling.
  const std::string vehicle =
      "platform: {simulated: {world: {name: free, tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]},"
      " start: {p_W: [0, 0, 1.5]}}, ft_sensor: {noise_force_N: 0, noise_torque_Nm: 0}}}\n"
      "link: {impair: {feedback: {enabled: true, delay_s: 0.005}, vehicle_state: {enabled: true, delay_s: 0.005}}}\n";
  return {{{"coupling_run.yaml", station}, {"decoupling.yaml", decoupling_for(method)}},
          {{"coupling_run.yaml", vehicle}}};
}

sim::Scenario load(const std::string& rel) {
  const char* src = std::getenv("TELEOP_SOURCE_DIR");
  const std::string root = src != nullptr ? src : TELEOP_SOURCE_DIR_DEFAULT;
  return sim::load_scenario(root + "/" + rel);
}

RunResult run(const sim::Scenario& scenario_in, Method method, const RunOptions& opt) {
  sim::Scenario scenario = scenario_in;
  if (opt.trials > 0) scenario.trials = opt.trials;
  service::LockstepHost runner(overrides(scenario_in, method, opt), false);
  const station::StationParams& sp = runner.station().config().core;

  const double period = scenario.duration_s + scenario.rest_s;
  const std::size_t n_intents = scenario.intents.size();
  // Multi-axis intents: sum of u over the steady window, per trial.
  std::vector<Vec6> dir_sum(static_cast<std::size_t>(scenario.trials) * n_intents, Vec6::Zero());
  std::vector<long> dir_n(dir_sum.size(), 0);

  std::ofstream trace;
  if (!opt.trace_csv.empty()) {
    trace.open(opt.trace_csv);
    trace << "t,u0,u1,u2,u3,u4,u5,axis,w0,w1,w2,w3,w4,w5,l0,l1,l2,l3,l4,l5,s0,s1,s2,s3,s4,s5\n";
  }
  std::vector<station::CouplingSample> samples;   // whole intents: time to speed
  std::vector<station::CouplingSample> settled;   // after kSettleS: off-axis ratios
  const double total_s = sim::total_duration_s(scenario);
  samples.reserve(static_cast<std::size_t>(total_s / runner.dt()) + 1);
  settled.reserve(samples.capacity());
  double t_arm = -1.0;  // the operator's script starts at the first arming
  for (;;) {
    runner.step();
    service::LockstepSample r = runner.last_sample();
    if (t_arm < 0.0 && r.station_mode == msgs::Mode::kTrack) t_arm = r.t;
    if (t_arm < 0.0) continue;
    r.t -= t_arm;  // scenario time
    if (r.t >= total_s) break;
    station::CouplingSample s;
    s.t = r.t;
    for (int i = 0; i < 3; ++i) {
      s.u_S[i] = r.v_ref_Sref[static_cast<std::size_t>(i)];
      s.u_S[3 + i] = r.w_ref_Sref[static_cast<std::size_t>(i)];
    }
    s.intended_axis = station::kNoIntent;
    const sim::Intent* in = sim::active_intent(scenario, r.t);
    if (in != nullptr && (in->kind == sim::IntentKind::kHoldDisplacement ||
                          in->kind == sim::IntentKind::kPush)) {
      const std::size_t idx = static_cast<std::size_t>(in - scenario.intents.data());
      const int trial = static_cast<int>(std::floor(r.t / period));
      if (!multi_axis(*in)) {
        s.intended_axis = sim::intended_axis(scenario, r.t);
        s.target_speed =
            kSpeedFraction * std::abs(intended_command(*in, sp)[s.intended_axis]);
      } else {
        const double t_local = r.t - trial * period;
        if (t_local >= in->start_s + in->ramp_s + 0.5 && t_local < in->end_s - in->ramp_s) {
          const std::size_t k = static_cast<std::size_t>(trial) * n_intents + idx;
          dir_sum[k] += s.u_S;
          ++dir_n[k];
        }
      }
    }
    samples.push_back(s);
    station::CouplingSample q = s;
    if (in != nullptr && r.t - std::floor(r.t / period) * period < in->start_s + kSettleS) {
      q.intended_axis = station::kNoIntent;
    }
    settled.push_back(q);
    if (trace.is_open()) {
      const station::DecouplingStatus& d = runner.station().last_output().decoupling;
      trace << s.t;
      for (int i = 0; i < 6; ++i) trace << ',' << s.u_S[i];
      trace << ',' << s.intended_axis;
      for (int i = 0; i < 6; ++i) trace << ',' << d.command_weight[i];
      for (int i = 0; i < 6; ++i) trace << ',' << d.level[i];
      for (int i = 0; i < 6; ++i) trace << ',' << d.stiffening[i];
      trace << '\n';
    }
  }

  RunResult out;
  out.segments = station::segment_coupling(samples);
  const std::vector<station::SegmentCoupling> ratios = station::segment_coupling(settled);
  if (ratios.size() != out.segments.size()) {
    throw std::runtime_error("coupling_eval: settled and whole segments do not pair up");
  }
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    out.segments[i].ratio_all = ratios[i].ratio_all;
    out.segments[i].ratio_same = ratios[i].ratio_same;
    out.segments[i].ratio_cross = ratios[i].ratio_cross;
  }
  for (int trial = 0; trial < scenario.trials; ++trial) {
    for (std::size_t idx = 0; idx < n_intents; ++idx) {
      const std::size_t k = static_cast<std::size_t>(trial) * n_intents + idx;
      if (dir_n[k] == 0) continue;
      const Vec6 mean = dir_sum[k] / static_cast<double>(dir_n[k]);
      const Vec6 want = intended_command(scenario.intents[idx], sp);
      DirectionResult d;
      d.intent = idx;
      d.trial = trial;
      const double c = mean.norm() > 0 ? mean.dot(want) / (mean.norm() * want.norm()) : -1.0;
      d.angle_deg = std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / M_PI;
      d.speed_fraction = mean.dot(want) / want.squaredNorm();
      out.directions.push_back(d);
    }
  }
  return out;
}

station::CouplingSummary summarise(const std::vector<RunResult>& runs) {
  station::CouplingSummary s;
  for (const RunResult& r : runs) {
    for (const station::SegmentCoupling& seg : r.segments) s.add(seg);
  }
  return s;
}

double mean_angle_deg(const std::vector<RunResult>& runs) {
  double sum = 0.0;
  int n = 0;
  for (const RunResult& r : runs) {
    for (const DirectionResult& d : r.directions) {
      sum += d.angle_deg;
      ++n;
    }
  }
  return n > 0 ? sum / n : -1.0;
}

double max_angle_deg(const std::vector<RunResult>& runs) {
  double m = -1.0;
  for (const RunResult& r : runs) {
    for (const DirectionResult& d : r.directions) m = std::max(m, d.angle_deg);
  }
  return m;
}

double mean_speed_fraction(const std::vector<RunResult>& runs) {
  double sum = 0.0;
  int n = 0;
  for (const RunResult& r : runs) {
    for (const DirectionResult& d : r.directions) {
      sum += d.speed_fraction;
      ++n;
    }
  }
  return n > 0 ? sum / n : -1.0;
}

}  // namespace teleop::coupling_eval
