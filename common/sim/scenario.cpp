#include "sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

namespace teleop::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The handle of a desktop 6-DoF device moves a few cm and a few tens of degrees; 1 m / 1 rad
// catches unit mistakes (mm, degrees) without constraining any real device.
constexpr double kMaxHandleDisplacement = 1.0;
// Intents are sampled by a 1 kHz loop at best.
constexpr double kMaxMultisineHz = 50.0;

std::string show(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string join(std::initializer_list<const char*> keys) {
  std::string out;
  for (const char* k : keys) {
    if (!out.empty()) out += ", ";
    out += k;
  }
  return out;
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Strict reading of one YAML document; every failure names file, key path, value and rule.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const YAML::Node& value,
                         const std::string& rule) const {
    throw std::runtime_error(file_ + ": '" + key + "' = " + show(value) + " " + rule);
  }
  const std::string& file() const { return file_; }
  [[noreturn]] void missing(const std::string& key) const {
    throw std::runtime_error(file_ + ": '" + key + "' is missing (required)");
  }

  void mapping(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap()) fail(key, n, "must be a mapping");
  }

  void only_keys(const YAML::Node& map, const std::string& prefix,
                 std::initializer_list<const char*> allowed) const {
    for (const auto& kv : map) {
      if (!kv.first.IsScalar())
        throw std::runtime_error(file_ + ": a key under '" + (prefix.empty() ? "(top level)" : prefix) +
                                 "' is " + show(kv.first) + ", keys must be plain names");
      const std::string k = kv.first.Scalar();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        fail(path(prefix, k), kv.second, "is not a known key (known: " + join(allowed) + ")");
      }
    }
  }

  static std::string path(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  YAML::Node require(const YAML::Node& map, const std::string& prefix,
                     const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) missing(path(prefix, key));
    return n;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    if (!n.IsScalar()) fail(key, n, "must be a number");
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, n, "must be a number");
    }
    if (!std::isfinite(v)) fail(key, n, "must be finite");
    return v;
  }

  long long integer(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, n, "must be an integer");
    try {
      return n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(key, n, "must be an integer");
    }
  }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar() || n.Scalar().empty()) fail(key, n, "must be a non-empty string");
    return n.Scalar();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& n, const std::string& key) const {
    const std::string rule = "must be a list of " + std::to_string(N) + " numbers";
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) fail(key, n, rule);
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      const YAML::Node e = n[i];
      if (!e.IsScalar()) fail(key, n, rule);
      try {
        v[i] = e.as<double>();
      } catch (const YAML::Exception&) {
        fail(key, n, rule);
      }
      if (!std::isfinite(v[i])) fail(key, n, "must be finite");
    }
    return v;
  }

  double positive(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v > 0)) fail(key, n, "must be > 0");
    return v;
  }
  double non_negative(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (!(v >= 0)) fail(key, n, "must be >= 0");
    return v;
  }

 private:
  std::string file_;
};

IntentKind parse_kind(const Reader& r, const YAML::Node& n, const std::string& key) {
  const std::string k = r.string(n, key);
  if (k == "hold_displacement") return IntentKind::kHoldDisplacement;
  if (k == "push") return IntentKind::kPush;
  if (k == "release") return IntentKind::kRelease;
  if (k == "multisine") return IntentKind::kMultisine;
  r.fail(key, n, "must be one of: hold_displacement, push, release, multisine");
}

// start_s, end_s (within the scenario, after the previous intent) and ramp_s.
void parse_interval(const Reader& r, const YAML::Node& n, const std::string& p, double duration_s,
                    double previous_end_s, Intent& in) {
  const std::string k_start = Reader::path(p, "start_s");
  const std::string k_end = Reader::path(p, "end_s");
  const YAML::Node n_start = r.require(n, p, "start_s");
  const YAML::Node n_end = r.require(n, p, "end_s");
  in.start_s = r.non_negative(n_start, k_start);
  if (in.start_s < previous_end_s) {
    r.fail(k_start, n_start,
           "must be >= the end of the previous intent (" + fmt(previous_end_s) + " s)");
  }
  in.end_s = r.number(n_end, k_end);
  if (!(in.end_s > in.start_s)) r.fail(k_end, n_end, "must be > start_s (" + fmt(in.start_s) + ")");
  if (in.end_s > duration_s) {
    r.fail(k_end, n_end, "must be <= duration_s (" + fmt(duration_s) + ")");
  }
  if (n["ramp_s"]) {
    const std::string k = Reader::path(p, "ramp_s");
    in.ramp_s = r.non_negative(n["ramp_s"], k);
    const double half = 0.5 * (in.end_s - in.start_s);
    if (in.ramp_s > half) {
      r.fail(k, n["ramp_s"], "must be <= half the intent length (" + fmt(half) + " s)");
    }
  }
}

// hold_displacement / push: the axis or direction, and the value.
void parse_directed(const Reader& r, const YAML::Node& n, const std::string& p, Intent& in) {
  const bool has_axis = static_cast<bool>(n["axis"]);
  const bool has_dir = static_cast<bool>(n["direction"]);
  if (!has_axis && !has_dir) {
    throw std::runtime_error(r.file() + ": '" + Reader::path(p, "axis") +
                             "' is missing (required: 'axis' or 'direction')");
  }
  if (has_axis && has_dir) {
    r.fail(Reader::path(p, "direction"), n["direction"], "must not be given together with 'axis'");
  }
  if (has_axis) {
    const std::string k = Reader::path(p, "axis");
    const long long a = r.integer(n["axis"], k);
    if (a < 0 || a > 5) r.fail(k, n["axis"], "must be in 0..5");
    in.axis = static_cast<int>(a);
    in.direction = Vec6::Unit(in.axis);
  } else {
    const std::string k = Reader::path(p, "direction");
    in.direction = r.vector<6>(n["direction"], k);
    if (in.direction.isZero(0.0)) r.fail(k, n["direction"], "must have a non-zero entry");
  }
  const std::string k_value = Reader::path(p, "value");
  const YAML::Node n_value = r.require(n, p, "value");
  in.value = r.number(n_value, k_value);
  if (in.kind == IntentKind::kHoldDisplacement &&
      in.target().cwiseAbs().maxCoeff() > kMaxHandleDisplacement) {
    r.fail(k_value, n_value, "must keep every axis within 1 m / 1 rad of the idle pose");
  }
}

// multisine: the signal, the amplitudes and the frequencies of each axis.
void parse_multisine(const Reader& r, const YAML::Node& n, const std::string& p, Intent& in) {
  if (n["signal"]) {
    const std::string k = Reader::path(p, "signal");
    const std::string s = r.string(n["signal"], k);
    if (s == "force") {
      in.signal = MultisineSignal::kForce;
    } else if (s == "displacement") {
      in.signal = MultisineSignal::kDisplacement;
    } else {
      r.fail(k, n["signal"], "must be one of: force, displacement");
    }
  }
  const std::string k_amp = Reader::path(p, "amplitudes");
  const YAML::Node n_amp = r.require(n, p, "amplitudes");
  in.amplitudes = r.vector<6>(n_amp, k_amp);
  if ((in.amplitudes.array() < 0).any()) r.fail(k_amp, n_amp, "must be >= 0 on every axis");
  if (in.signal == MultisineSignal::kDisplacement &&
      in.amplitudes.maxCoeff() > kMaxHandleDisplacement) {
    r.fail(k_amp, n_amp, "must keep every axis within 1 m / 1 rad of the idle pose");
  }
  const std::string k_f = Reader::path(p, "frequencies_hz");
  const YAML::Node n_f = r.require(n, p, "frequencies_hz");
  if (!n_f.IsSequence() || n_f.size() != 6) {
    r.fail(k_f, n_f, "must be a list of 6 lists of frequencies (one per axis)");
  }
  for (int axis = 0; axis < 6; ++axis) {
    const std::string k_axis = k_f + "[" + std::to_string(axis) + "]";
    const YAML::Node list = n_f[axis];
    if (!list.IsSequence()) r.fail(k_axis, list, "must be a list of frequencies [Hz]");
    for (std::size_t j = 0; j < list.size(); ++j) {
      const std::string k_j = k_axis + "[" + std::to_string(j) + "]";
      const double f = r.number(list[j], k_j);
      if (!(f > 0 && f <= kMaxMultisineHz)) r.fail(k_j, list[j], "must be in (0, 50] Hz");
      in.frequencies_hz[axis].push_back(f);
    }
    if (in.amplitudes[axis] > 0 && in.frequencies_hz[axis].empty()) {
      r.fail(k_axis, list, "must not be empty when amplitudes[" + std::to_string(axis) + "] > 0");
    }
  }
}

Intent parse_intent(const Reader& r, const YAML::Node& n, const std::string& p,
                    double duration_s, double previous_end_s) {
  r.mapping(n, p);
  const IntentKind kind = parse_kind(r, r.require(n, p, "kind"), Reader::path(p, "kind"));
  switch (kind) {
    case IntentKind::kHoldDisplacement:
    case IntentKind::kPush:
      r.only_keys(n, p, {"start_s", "end_s", "kind", "axis", "direction", "value", "ramp_s"});
      break;
    case IntentKind::kRelease:
      r.only_keys(n, p, {"start_s", "end_s", "kind", "ramp_s"});
      break;
    case IntentKind::kMultisine:
      r.only_keys(n, p,
                  {"start_s", "end_s", "kind", "signal", "amplitudes", "frequencies_hz", "ramp_s"});
      break;
  }
  Intent in;
  in.kind = kind;
  parse_interval(r, n, p, duration_s, previous_end_s, in);
  if (kind == IntentKind::kHoldDisplacement || kind == IntentKind::kPush) parse_directed(r, n, p, in);
  if (kind == IntentKind::kMultisine) parse_multisine(r, n, p, in);
  return in;
}

Scenario parse_root(const Reader& r, const YAML::Node& root, const std::string& source) {
  r.mapping(root, "<document>");
  r.only_keys(root, "", {"name", "duration_s", "trials", "rest_s", "intents"});
  Scenario s;
  s.source = source;
  s.name = r.string(r.require(root, "", "name"), "name");
  s.duration_s = r.positive(r.require(root, "", "duration_s"), "duration_s");
  if (root["trials"]) {
    const long long t = r.integer(root["trials"], "trials");
    if (t < 1 || t > 100000) r.fail("trials", root["trials"], "must be in 1..100000");
    s.trials = static_cast<int>(t);
  }
  if (root["rest_s"]) s.rest_s = r.non_negative(root["rest_s"], "rest_s");

  const YAML::Node intents = r.require(root, "", "intents");
  if (!intents.IsSequence()) r.fail("intents", intents, "must be a list of intents");
  double previous_end = 0.0;
  for (std::size_t i = 0; i < intents.size(); ++i) {
    const std::string p = "intents[" + std::to_string(i) + "]";
    s.intents.push_back(parse_intent(r, intents[i], p, s.duration_s, previous_end));
    previous_end = s.intents.back().end_s;
  }

  return s;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(source_name + ": YAML syntax error at line " +
                             std::to_string(e.mark.line + 1) + ", column " +
                             std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
  return parse_root(Reader(source_name), root, source_name);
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
