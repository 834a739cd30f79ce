#include "sim/scenario.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "sim/scenario_fields.hpp"

namespace teleop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The handle of a desktop 6-DoF device moves a few cm and a few tens of degrees; 1 m / 1 rad
// catches unit mistakes (mm, degrees) without constraining any real device.
constexpr double kMaxHandleDisplacement = 1.0;
// Intents are sampled by a 1 kHz loop at best.
constexpr double kMaxMultisineHz = 50.0;

using config::format_number;

std::string show(const Vec6& v) {
  std::string out = "[";
  for (int i = 0; i < 6; ++i) out += (i ? ", " : "") + format_number(v[i]);
  return out + "]";
}

std::string show(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_number(v[i]);
  return out + "]";
}

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& rule) {
  throw std::invalid_argument("'" + key + "' = " + value + " " + rule);
}

}  // namespace

void check_interval(const Intent& in, const config::FieldPaths& paths) {
  const double half = 0.5 * (in.end_s - in.start_s);
  if (in.ramp_s > half)
    fail(paths.at(&in.ramp_s), format_number(in.ramp_s),
         "must be <= half the intent length (" + format_number(half) + " s)");
}

void check_directed(Intent& in, const IntentKeys& k, const config::FieldPaths& paths) {
  const std::string& axis = paths.at(&k.axis);
  const std::string& direction = paths.at(&k.direction);
  if (!k.axis && !k.direction)
    throw std::invalid_argument("missing required key '" + axis + "' (or '" + direction + "')");
  if (k.axis && k.direction)
    fail(direction, show(*k.direction), "must not be given together with '" + axis + "'");
  if (k.direction && k.direction->isZero(0.0)) fail(direction, show(*k.direction), "must have a non-zero entry");
  in.axis = k.axis.value_or(-1);
  in.direction = k.axis ? Vec6(Vec6::Unit(*k.axis)) : *k.direction;
  if (in.kind == IntentKind::kHoldDisplacement && in.target().cwiseAbs().maxCoeff() > kMaxHandleDisplacement)
    fail(paths.at(&in.value), format_number(in.value), "must keep every axis within 1 m / 1 rad of the idle pose");
}

void check_multisine(Intent& in, const IntentKeys& k, const config::FieldPaths& paths) {
  const std::string& amplitudes = paths.at(&in.amplitudes);
  if (in.signal == MultisineSignal::kDisplacement && in.amplitudes.maxCoeff() > kMaxHandleDisplacement)
    fail(amplitudes, show(in.amplitudes), "must keep every axis within 1 m / 1 rad of the idle pose");
  const std::string& key = paths.at(&k.frequencies_hz);
  if (k.frequencies_hz.size() != 6)
    fail(key, "a list of " + std::to_string(k.frequencies_hz.size()), "must be 6 lists of frequencies (one per axis)");
  for (int axis = 0; axis < 6; ++axis) {
    const std::string k_axis = key + "[" + std::to_string(axis) + "]";
    const std::vector<double>& list = k.frequencies_hz[axis];
    for (std::size_t j = 0; j < list.size(); ++j)
      if (!(list[j] > 0 && list[j] <= kMaxMultisineHz))
        fail(k_axis + "[" + std::to_string(j) + "]", format_number(list[j]), "must be in (0, 50] Hz");
    if (in.amplitudes[axis] > 0 && list.empty())
      fail(k_axis, show(list), "must not be empty when '" + amplitudes + "' entry " + std::to_string(axis) + " > 0");
    in.frequencies_hz[axis] = list;
  }
}

Scenario read_scenario(const config::Map& m) {
  Scenario s;
  config::read(m, s, [](auto& v, Scenario& x) { fields(v, x); });
  s.source = m.display_name();
  return s;
}

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  const config::Map m = config::Map::from_string(yaml_text, source_name);
  Scenario s = read_scenario(m);
  m.finish();
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path);
}

double total_duration_s(const Scenario& s) {
  return s.trials * s.duration_s + (s.trials - 1) * s.rest_s;
}

TrialTime trial_time(const Scenario& s, double t) {
  TrialTime tt;
  if (t < 0) {
    tt.t_local = t;
    tt.resting = true;
    return tt;
  }
  const double period = s.duration_s + s.rest_s;
  const int k = static_cast<int>(std::floor(t / period));
  // No rest follows the last trial.
  if (k >= s.trials || t >= total_duration_s(s)) {
    tt.trial = s.trials;
    tt.t_local = t - total_duration_s(s);
    tt.resting = true;
    return tt;
  }
  tt.trial = k;
  tt.t_local = t - k * period;
  tt.resting = tt.t_local >= s.duration_s;
  return tt;
}

const Intent* active_intent(const Scenario& s, double t) {
  const TrialTime tt = trial_time(s, t);
  if (tt.resting) return nullptr;
  for (const Intent& in : s.intents) {
    if (tt.t_local >= in.start_s && tt.t_local < in.end_s) return &in;
    if (in.start_s > tt.t_local) break;
  }
  return nullptr;
}

int intended_axis(const Scenario& s, double t) {
  const Intent* in = active_intent(s, t);
  if (in == nullptr ||
      (in->kind != IntentKind::kHoldDisplacement && in->kind != IntentKind::kPush)) {
    return -1;
  }
  if (in->axis >= 0) return in->axis;
  int axis = 0;
  in->direction.cwiseAbs().maxCoeff(&axis);
  return axis;
}

Vec6 intended_direction(const Scenario& s, double t) {
  const Intent* in = active_intent(s, t);
  if (in == nullptr ||
      (in->kind != IntentKind::kHoldDisplacement && in->kind != IntentKind::kPush)) {
    return Vec6::Zero();
  }
  return in->value >= 0 ? in->direction : Vec6(-in->direction);
}

double intent_envelope(const Intent& in, double t_local) {
  if (t_local < in.start_s || t_local >= in.end_s) return 0.0;
  if (in.ramp_s <= 0.0) return 1.0;
  const double from_edge = std::min(t_local - in.start_s, in.end_s - t_local);
  if (from_edge >= in.ramp_s) return 1.0;
  return 0.5 * (1.0 - std::cos(kPi * from_edge / in.ramp_s));
}

Vec6 multisine_value(const Intent& in, double t_local) {
  Vec6 out = Vec6::Zero();
  const double env = intent_envelope(in, t_local);
  if (env == 0.0) return out;
  const double tau = t_local - in.start_s;
  for (int axis = 0; axis < 6; ++axis) {
    const auto& f = in.frequencies_hz[axis];
    const double n = static_cast<double>(f.size());
    if (f.empty() || in.amplitudes[axis] == 0.0) continue;
    double sum = 0.0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      // Schroeder phases keep the crest factor low for a given spectrum.
      const double kk = static_cast<double>(k + 1);
      const double phase = -kPi * kk * (kk - 1.0) / n;
      sum += std::sin(2.0 * kPi * f[k] * tau + phase);
    }
    out[axis] = env * in.amplitudes[axis] * sum / n;
  }
  return out;
}

}  // namespace teleop::sim
