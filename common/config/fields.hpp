#pragma once
// One parameter list per config section, written once and read three ways.
//
// A section's list is a template function over a visitor (Drake's `Serialize(Archive*)`):
//
//   template <class V> void fields(V& v, DelayScalingParams& p) {
//     v("min_scale", p.min_scale, "-", rule::positive() & rule::at_most(1.0), "floor of the scale");
//     v.section("lock", "axis lock", [&](auto& s) { s.choice("initial", p.initial, kNames, "..."); });
//   }
//
// The visitors: config::Loader fills the struct from a Map strictly (missing required key,
// wrong type and broken rule are ConfigErrors naming file, key, value and rule; unknown keys
// fail at Map::finish()); config::Documenter lists every key with its type, default, unit,
// rule and description (docs/config.md); config::Collector lists the numbers a section
// holds (teleop-identify writes its overlay with it). A rule may name another field of the
// same list by reference (rule::above(p.reference_rtt_s)): the visitors print its key.

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "config/yaml_map.hpp"

namespace teleop::config {

// Where each visited member sits in the file ("rate_control.v_max"): rules that compare
// with another member name it by this.
using FieldPaths = std::map<const void*, std::string>;

// One bound of a numeric rule; a Rule holds all that must hold, checked in order.
struct Bound {
  enum Op { kGt, kGe, kLe, kClosed, kLeftOpen } op = kGe;
  double lo = 0.0, hi = 0.0;
  const double* ref = nullptr;  // kGt/kGe against another member of the list
  std::string note;             // appended to the rule text: "(1000 h)"
  std::string text(const FieldPaths& paths) const;
  bool ok(double v) const;
};

struct Rule {
  std::vector<Bound> bounds;
  bool required = false;  // the key must be present (no default)
  Rule operator&(const Rule& o) const {
    Rule r = *this;
    r.bounds.insert(r.bounds.end(), o.bounds.begin(), o.bounds.end());
    r.required = required || o.required;
    return r;
  }
  // "> 0 and <= 1"; "" when there is no bound.
  std::string text(const FieldPaths& paths) const;
  // Fails with the first bound `value` breaks: "'key' = value must be <bound>".
  void check(const Map& m, const std::string& key, double value, const FieldPaths& paths,
             const std::string& entry = "") const;
};

namespace rule {
inline Rule any() { return {}; }
inline Rule required() { return Rule{{}, true}; }
inline Rule positive() { return Rule{{{Bound::kGt, 0.0}}}; }
inline Rule non_negative() { return Rule{{{Bound::kGe, 0.0}}}; }
inline Rule at_least(double lo) { return Rule{{{Bound::kGe, lo}}}; }
inline Rule at_most(double hi, std::string note = "") { return Rule{{{Bound::kLe, 0.0, hi, nullptr, std::move(note)}}}; }
inline Rule in(double lo, double hi, std::string note = "") {
  return Rule{{{Bound::kClosed, lo, hi, nullptr, std::move(note)}}};
}
inline Rule in_left_open(double lo, double hi) { return Rule{{{Bound::kLeftOpen, lo, hi}}}; }
// Greater than another member of the same list, visited before this one.
inline Rule above(const double& other) { return Rule{{{Bound::kGt, 0.0, 0.0, &other}}}; }
}  // namespace rule

// A member shown in the file as a diagonal [N numbers] (an inertia matrix).
template <int N>
struct Diagonal {
  Eigen::Matrix<double, N, N>& matrix;
};

// A member held in integer nanoseconds, shown in the file in seconds.
struct NanosAsSeconds {
  std::int64_t& ns;
};

// Names of an enum's values in the file, in the order the rule lists them.
template <class E>
using Choices = std::initializer_list<std::pair<const char*, E>>;

namespace detail {
template <class T>
struct VecSize : std::integral_constant<int, 0> {};
template <int N>
struct VecSize<Eigen::Matrix<double, N, 1>> : std::integral_constant<int, N> {};
template <class T>
constexpr bool is_narrow_int = std::is_integral_v<T> && !std::is_same_v<T, bool> && sizeof(T) < sizeof(int);
template <class E>
const char* name_of(const E& value, Choices<E> choices) {
  for (const auto& c : choices)
    if (c.second == value) return c.first;
  return choices.begin()->first;
}
}  // namespace detail

// Fills a struct from a Map. `paths` is shared by the loaders of one file.
class Loader {
 public:
  Loader(const Map& m, FieldPaths& paths) : m_(m), paths_(paths) {}
  const Map& map() const { return m_; }

  template <class T>
  void operator()(const char* key, T& value, const char* /*unit*/, const Rule& rule, const char* /*doc*/) {
    constexpr int N = detail::VecSize<T>::value;
    if constexpr (N > 0) {
      const std::vector<double> def(value.data(), value.data() + N);
      const auto v = rule.required ? m_.required_vector(key, N) : m_.get_vector(key, def);
      for (int i = 0; i < N; ++i) rule.check(m_, key, v[i], paths_, "entry " + std::to_string(i));
      value = Eigen::Map<const T>(v.data());
    } else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
      int ms = static_cast<int>(value.count());
      (*this)(key, ms, "", rule, "");
      value = std::chrono::milliseconds(ms);
    } else if constexpr (detail::is_narrow_int<T>) {
      int wide = value;
      (*this)(key, wide, "", rule, "");
      value = static_cast<T>(wide);
    } else {
      const T v = rule.required ? m_.required<T>(key) : m_.get<T>(key, value);
      if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
        rule.check(m_, key, static_cast<double>(v), paths_);
      value = v;
    }
    paths_[&value] = m_.path(key);
  }
  template <int N>
  void operator()(const char* key, Diagonal<N> d, const char* unit, const Rule& rule, const char* doc) {
    Eigen::Matrix<double, N, 1> diag = d.matrix.diagonal();
    (*this)(key, diag, unit, rule, doc);
    d.matrix = diag.asDiagonal();
  }
  void operator()(const char* key, NanosAsSeconds n, const char* unit, const Rule& rule, const char* doc) {
    double s = static_cast<double>(n.ns) * 1e-9;
    (*this)(key, s, unit, rule, doc);
    n.ns = static_cast<std::int64_t>(std::llround(s * 1e9));
  }
  template <class E>
  void choice(const char* key, E& value, Choices<E> choices, const char* /*doc*/) {
    std::vector<std::string> names;
    for (const auto& c : choices) names.push_back(c.first);
    const std::string name = one_of(m_, key, m_.get<std::string>(key, detail::name_of(value, choices)), names);
    for (const auto& c : choices)
      if (name == c.first) value = c.second;
  }
  // An optional mapping: its fields keep their defaults when it is absent.
  template <class F>
  void section(const char* key, const char* /*doc*/, F&& fields) {
    if (const auto c = m_.optional_child(key)) {
      Loader sub(*c, paths_);
      fields(sub);
    }
  }
  template <class F>
  void required_section(const char* key, const char* /*doc*/, F&& fields) {
    Loader sub(m_.child(key), paths_);
    fields(sub);
  }
  // An optional list of mappings, each element filled by fields(visitor, element).
  template <class T, class F>
  void list(const char* key, std::vector<T>& out, const char* /*doc*/, F&& fields) {
    for (const Map& item : m_.optional_list(key)) {
      T element{};
      Loader sub(item, paths_);
      fields(sub, element);
      out.push_back(element);
    }
  }

 private:
  const Map& m_;
  FieldPaths& paths_;
};

// One row of the key reference.
struct FieldDoc {
  std::string path, type, default_value, unit, rule, doc;
};

// Lists the keys of a section list with the defaults of the struct visited.
class Documenter {
 public:
  Documenter(std::string prefix, std::vector<FieldDoc>& rows, FieldPaths& paths)
      : prefix_(std::move(prefix)), rows_(rows), paths_(paths) {}

  template <class T>
  void operator()(const char* key, T& value, const char* unit, const Rule& rule, const char* doc) {
    paths_[&value] = prefix_ + key;
    rows_.push_back({prefix_ + key, type_of<T>(), default_of(value), unit, rule_text(rule), doc});
  }
  template <int N>
  void operator()(const char* key, Diagonal<N> d, const char* unit, const Rule& rule, const char* doc) {
    Eigen::Matrix<double, N, 1> diag = d.matrix.diagonal();
    rows_.push_back({prefix_ + key, type_of<decltype(diag)>(), default_of(diag), unit, rule_text(rule), doc});
  }
  void operator()(const char* key, NanosAsSeconds n, const char* unit, const Rule& rule, const char* doc) {
    rows_.push_back({prefix_ + key, "number", format_number(static_cast<double>(n.ns) * 1e-9), unit, rule_text(rule), doc});
  }
  template <class E>
  void choice(const char* key, E& value, Choices<E> choices, const char* doc) {
    std::string names;
    for (const auto& c : choices) names += (names.empty() ? "" : " \\| ") + std::string(c.first);
    rows_.push_back({prefix_ + key, "choice", detail::name_of(value, choices), "", "one of " + names, doc});
  }
  template <class F>
  void section(const char* key, const char* doc, F&& fields) {
    rows_.push_back({prefix_ + key, "section", "", "", "", doc});
    Documenter sub(prefix_ + key + ".", rows_, paths_);
    fields(sub);
  }
  template <class F>
  void required_section(const char* key, const char* doc, F&& fields) {
    rows_.push_back({prefix_ + key, "section", "", "", "required", doc});
    Documenter sub(prefix_ + key + ".", rows_, paths_);
    fields(sub);
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& /*out*/, const char* doc, F&& fields) {
    rows_.push_back({prefix_ + key, "list", "[]", "", "", doc});
    T element{};
    Documenter sub(prefix_ + key + "[i].", rows_, paths_);
    fields(sub, element);
  }

 private:
  std::string rule_text(const Rule& r) const {
    const std::string t = r.text(paths_);
    return r.required ? (t.empty() ? "required" : "required, " + t) : t;
  }
  template <class T>
  static std::string type_of() {
    if constexpr (detail::VecSize<T>::value > 0) return std::to_string(detail::VecSize<T>::value) + " numbers";
    else if constexpr (std::is_same_v<T, bool>) return "bool";
    else if constexpr (std::is_same_v<T, std::string>) return "string";
    else if constexpr (std::is_same_v<T, std::vector<std::string>>) return "list of strings";
    else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) return "integer";
    else if constexpr (std::is_floating_point_v<T>) return "number";
    else return "integer";
  }
  template <class T>
  static std::string default_of(const T& v) {
    if constexpr (detail::VecSize<T>::value > 0) {
      std::string s = "[";
      for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
      return s + "]";
    } else if constexpr (std::is_same_v<T, bool>) {
      return v ? "true" : "false";
    } else if constexpr (std::is_same_v<T, std::string>) {
      return v.empty() ? "\"\"" : v;
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
      return s + "]";
    } else if constexpr (std::is_same_v<T, std::chrono::milliseconds>) {
      return std::to_string(v.count());
    } else {
      return format_number(static_cast<double>(v));
    }
  }
  std::string prefix_;
  std::vector<FieldDoc>& rows_;
  FieldPaths& paths_;
};

// The numeric lists of a section as (key, values), in list order: how a tool that computed
// the values writes them under the keys the loader reads.
class Collector {
 public:
  explicit Collector(std::vector<std::pair<std::string, std::vector<double>>>& out) : out_(out) {}
  template <class T>
  void operator()(const char* key, T& value, const char*, const Rule&, const char*) {
    if constexpr (detail::VecSize<T>::value > 0)
      out_.emplace_back(key, std::vector<double>(value.data(), value.data() + value.size()));
  }
  template <int N>
  void operator()(const char* key, Diagonal<N> d, const char* u, const Rule& r, const char* doc) {
    Eigen::Matrix<double, N, 1> diag = d.matrix.diagonal();
    (*this)(key, diag, u, r, doc);
  }
  void operator()(const char*, NanosAsSeconds, const char*, const Rule&, const char*) {}
  template <class E>
  void choice(const char*, E&, Choices<E>, const char*) {}
  template <class F>
  void section(const char*, const char*, F&&) {}
  template <class F>
  void required_section(const char*, const char*, F&&) {}
  template <class T, class F>
  void list(const char*, std::vector<T>&, const char*, F&&) {}

 private:
  std::vector<std::pair<std::string, std::vector<double>>>& out_;
};

// Reads `s` from `m` through `fields(Loader&, S&)` (found by argument-dependent lookup, or
// given). Keys of `m` that the list does not name are left for Map::finish() to reject.
template <class S, class F>
void read(const Map& m, S& s, F&& fields) {
  FieldPaths paths;
  Loader v(m, paths);
  fields(v, s);
}

// The rows of `fields` visited on a default `S`, keys under `prefix` ("rate_control.").
template <class S, class F>
std::vector<FieldDoc> document(const std::string& prefix, F&& fields) {
  S s{};
  std::vector<FieldDoc> rows;
  FieldPaths paths;
  Documenter v(prefix, rows, paths);
  fields(v, s);
  return rows;
}

// Markdown: one table of every row, for docs/config.md.
std::string markdown_table(const std::vector<FieldDoc>& rows);

}  // namespace teleop::config
