#include "link/impairment_config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "link/impairment_fields.hpp"

namespace teleop::link {
namespace {

// Shortest text that reads back as the same double, so the message shows what was given.
std::string show(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  std::string out = s.str();
  // precision 17 prints 0.10000000000000001; retry shorter while it still round-trips.
  for (int p = 1; p < 17; ++p) {
    std::ostringstream t;
    t.precision(p);
    t << v;
    if (std::strtod(t.str().c_str(), nullptr) == v) return t.str();
  }
  return out;
}

[[noreturn]] void fail(const std::string& key, double value, const std::string& rule) {
  throw std::invalid_argument(key + " = " + show(value) + " " + rule);
}

// NaN fails every comparison, so each check is written as "not inside" to reject it too.
void probability(const std::string& key, double v) {
  if (!(v >= 0.0 && v <= 1.0)) fail(key, v, "must be in [0, 1]");
}
void non_negative(const std::string& key, double v) {
  if (!(v >= 0.0 && std::isfinite(v))) fail(key, v, "must be finite and >= 0");
}
void positive(const std::string& key, double v) {
  if (!(v > 0.0 && std::isfinite(v))) fail(key, v, "must be finite and > 0");
}

}  // namespace

void validate(const ImpairmentConfig& given, const std::string& prefix) {
  const std::string k = prefix.empty() ? "" : prefix + ".";
  ImpairmentConfig c = given;  // the keys of its members, from the parameter list
  const config::FieldPaths key = config::paths_of(k, [&](auto& v) { fields(v, c); });
  const auto local = [&](const void* member) { return key.at(member).substr(k.size()); };
  non_negative(key.at(&c.delay_s), c.delay_s);

  non_negative(key.at(&c.jitter.a), c.jitter.a);
  if (c.jitter.kind == JitterKind::kTrace && c.jitter.trace_file.empty())
    throw std::invalid_argument(key.at(&c.jitter.trace_file) + " must be set when " + key.at(&c.jitter.kind) + " = " +
                                to_string(JitterKind::kTrace));

  for (const double* p : {&c.loss.p, &c.loss.p_good_to_bad, &c.loss.p_bad_to_good, &c.loss.loss_in_good,
                          &c.loss.loss_in_bad})
    probability(key.at(p), *p);
  if (c.loss.kind == LossKind::kGilbertElliott && c.loss.p_good_to_bad > 0.0 && c.loss.p_bad_to_good == 0.0)
    fail(key.at(&c.loss.p_bad_to_good), 0.0,
         "must be > 0 when " + local(&c.loss.p_good_to_bad) + " > 0 (the link would never recover)");

  probability(key.at(&c.duplicate_p), c.duplicate_p);
  probability(key.at(&c.reorder_p), c.reorder_p);

  non_negative(key.at(&c.reorder_extra_delay_s), c.reorder_extra_delay_s);
  if (c.reorder_p > 0.0 && c.reorder_extra_delay_s == 0.0)
    fail(key.at(&c.reorder_extra_delay_s), 0.0, "must be > 0 when " + local(&c.reorder_p) + " > 0");

  for (std::size_t i = 0; i < c.outages.size(); ++i) {
    Outage& o = c.outages[i];
    const config::FieldPaths at =
        config::paths_of(key.at(&c.outages) + "[" + std::to_string(i) + "].", [&](auto& v) { fields(v, o); });
    non_negative(at.at(&o.start_s), o.start_s);
    positive(at.at(&o.duration_s), o.duration_s);
  }
  if (c.max_in_flight == 0) throw std::invalid_argument(key.at(&c.max_in_flight) + " = 0 must be >= 1");
}

std::vector<double> load_delay_trace(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open delay trace");
  std::vector<double> trace_s;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto last = line.find_last_not_of(" \t\r");
    const std::string text = line.substr(first, last - first + 1);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    const std::string where = path + ":" + std::to_string(n) + ": ";
    if (end != text.c_str() + text.size() || errno == ERANGE)
      throw std::invalid_argument(where + "'" + text + "' is not a number");
    if (!(v >= 0.0 && std::isfinite(v)))
      throw std::invalid_argument(where + "delay " + text + " must be finite and >= 0 [s]");
    trace_s.push_back(v);
  }
  if (trace_s.empty()) throw std::invalid_argument(path + ": delay trace has no values");
  return trace_s;
}

std::string to_string(JitterKind k) {
  switch (k) {
    case JitterKind::kNone: return "none";
    case JitterKind::kUniform: return "uniform";
    case JitterKind::kNormal: return "normal";
    case JitterKind::kTrace: return "trace";
  }
  return "unknown";
}

std::string to_string(LossKind k) {
  switch (k) {
    case LossKind::kNone: return "none";
    case LossKind::kBernoulli: return "bernoulli";
    case LossKind::kGilbertElliott: return "gilbert_elliott";
  }
  return "unknown";
}

JitterKind jitter_kind_from_string(const std::string& s) {
  for (auto k : {JitterKind::kNone, JitterKind::kUniform, JitterKind::kNormal, JitterKind::kTrace})
    if (s == to_string(k)) return k;
  throw std::invalid_argument("unknown jitter kind '" + s +
                              "' (expected none | uniform | normal | trace)");
}

LossKind loss_kind_from_string(const std::string& s) {
  for (auto k : {LossKind::kNone, LossKind::kBernoulli, LossKind::kGilbertElliott})
    if (s == to_string(k)) return k;
  throw std::invalid_argument("unknown loss kind '" + s +
                              "' (expected none | bernoulli | gilbert_elliott)");
}

}  // namespace teleop::link
