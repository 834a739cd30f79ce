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
// config::paths_of() lists where each member of a list sits, so a check written beside the
// list (a struct's validate()) names its keys without spelling them again.

#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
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
  enum Op { kGt, kGe, kLe, kClosed, kLeftOpen, kDiffers, kPredicate } op = kGe;
  double lo = 0.0, hi = 0.0;
  const double* ref = nullptr;  // kGt/kGe/kLe against another member of the list
  const int* int_ref = nullptr;  // kDiffers: another integer member
  bool (*predicate)(double) = nullptr;  // kPredicate, stated by `note`
  std::string note;             // appended to the rule text: "(1000 h)"
  std::string text(const FieldPaths& paths) const;
  bool ok(double v) const;
};

struct Rule {
  std::vector<Bound> bounds;
  bool required = false;  // the key must be present (no default)
  // A vector of unit norm (within 1e-6, then normalized): "must be a unit <unit_of> (norm shown)".
  std::string unit_of;
  // A rule on a string value: ok(text), stated as "must be <text_rule>".
  bool (*text_ok)(const std::string&) = nullptr;
  std::string text_rule;
  Rule operator&(const Rule& o) const {
    Rule r = *this;
    r.bounds.insert(r.bounds.end(), o.bounds.begin(), o.bounds.end());
    r.required = required || o.required;
    if (o.text_ok) r.text_ok = o.text_ok, r.text_rule = o.text_rule;
    if (!o.unit_of.empty()) r.unit_of = o.unit_of;
    return r;
  }
  // "> 0 and <= 1"; "" when there is no bound.
  std::string text(const FieldPaths& paths) const;
  // Fails with the first bound `value` breaks: "'key' = value must be <bound>".
  void check(const Map& m, const std::string& key, double value, const FieldPaths& paths,
             const std::string& entry = "") const;
};

namespace rule {
// One bound as a rule: op against lo / hi.
inline Rule bound(Bound::Op op, double lo, double hi = 0.0, std::string note = "") {
  Bound b;
  b.op = op;
  b.lo = lo;
  b.hi = hi;
  b.note = std::move(note);
  Rule r;
  r.bounds.push_back(std::move(b));
  return r;
}
inline Rule any() { return {}; }
inline Rule required() {
  Rule r;
  r.required = true;
  return r;
}
inline Rule positive() { return bound(Bound::kGt, 0.0); }
inline Rule non_negative() { return bound(Bound::kGe, 0.0); }
inline Rule at_least(double lo) { return bound(Bound::kGe, lo); }
inline Rule at_most(double hi, std::string note = "") { return bound(Bound::kLe, 0.0, hi, std::move(note)); }
inline Rule in(double lo, double hi, std::string note = "") { return bound(Bound::kClosed, lo, hi, std::move(note)); }
inline Rule in_left_open(double lo, double hi) { return bound(Bound::kLeftOpen, lo, hi); }
inline Rule unit_norm(std::string what) {
  Rule r;
  r.unit_of = std::move(what);
  return r;
}
inline Rule text(bool (*ok)(const std::string&), std::string rule) {
  Rule r;
  r.text_ok = ok;
  r.text_rule = std::move(rule);
  return r;
}
// An integer that must differ from another member of the list (two buttons).
inline Rule differs_from(const int& other) {
  Rule r = bound(Bound::kDiffers, 0.0);
  r.bounds[0].int_ref = &other;
  return r;
}
// Any other rule on a number, stated as "must <text>".
inline Rule number(bool (*ok)(double), std::string text) {
  Rule r = bound(Bound::kPredicate, 0.0, 0.0, std::move(text));
  r.bounds[0].predicate = ok;
  return r;
}
// Greater than another member of the same list, visited before this one.
inline Rule above(const double& other) {
  Rule r = bound(Bound::kGt, 0.0);
  r.bounds[0].ref = &other;
  return r;
}
// At least / at most another member of the same list, visited before this one.
inline Rule not_below(const double& other) {
  Rule r = bound(Bound::kGe, 0.0);
  r.bounds[0].ref = &other;
  return r;
}
inline Rule not_above(const double& other) {
  Rule r = bound(Bound::kLe, 0.0);
  r.bounds[0].ref = &other;
  return r;
}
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

// A duration member shown in the file in milliseconds (>= 0, <= 1000 h); for the optional
// one 0 means none (infinite).
struct DurationMs {
  std::chrono::nanoseconds& d;
};
struct OptionalDurationMs {
  std::optional<std::chrono::nanoseconds>& d;
};

// A member that may be absent (no default): set only when the file gives the key, and then
// checked by the rule.
template <class T>
struct Optional {
  std::optional<T>& value;
};

namespace detail {
// 1000 h: far beyond any sensible duration, far below what int64 nanoseconds hold.
inline constexpr double kMaxDurationMs = 3.6e9;
inline Rule duration_rule() { return rule::non_negative() & rule::at_most(kMaxDurationMs, "(1000 h)"); }
inline double to_ms(std::chrono::nanoseconds d) { return std::chrono::duration<double, std::milli>(d).count(); }
inline std::chrono::nanoseconds from_ms(double ms) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double, std::milli>(ms));
}
}  // namespace detail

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
template <class T>
T zero() {
  if constexpr (VecSize<T>::value > 0) return T::Zero();
  else return T{};
}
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
  Loader(Map m, FieldPaths& paths) : m_(std::move(m)), paths_(paths) {}
  const Map& map() const { return m_; }
  // Where the members visited so far sit ("intents[0].start_s"), for validate() steps.
  const FieldPaths& paths() const { return paths_; }

  template <class T>
  void operator()(const char* key, T& value, const char* /*unit*/, const Rule& rule, const char* /*doc*/) {
    constexpr int N = detail::VecSize<T>::value;
    if constexpr (N > 0) {
      const std::vector<double> def(value.data(), value.data() + N);
      const auto v = rule.required ? m_.required_vector(key, N) : m_.get_vector(key, def);
      for (int i = 0; i < N; ++i) rule.check(m_, key, v[i], paths_, "entry " + std::to_string(i));
      value = Eigen::Map<const T>(v.data());
      if (!rule.unit_of.empty()) {
        m_.check(key, std::abs(value.norm() - 1.0) <= 1e-6, value.norm(), "must be a unit " + rule.unit_of + " (norm shown)");
        value.normalize();
      }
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
      if constexpr (std::is_same_v<T, std::string>)
        m_.check(key, !rule.text_ok || rule.text_ok(v), v, "must be " + rule.text_rule);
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
  void operator()(const char* key, DurationMs n, const char* unit, const Rule& rule, const char* doc) {
    double ms = detail::to_ms(n.d);
    (*this)(key, ms, unit, detail::duration_rule() & rule, doc);
    n.d = detail::from_ms(ms);
  }
  void operator()(const char* key, OptionalDurationMs n, const char* unit, const Rule& rule, const char* doc) {
    double ms = n.d ? detail::to_ms(*n.d) : 0.0;
    (*this)(key, ms, unit, detail::duration_rule() & rule, doc);
    n.d = ms == 0.0 ? std::nullopt : std::optional<std::chrono::nanoseconds>(detail::from_ms(ms));
  }
  template <class T>
  void operator()(const char* key, Optional<T> o, const char* unit, const Rule& rule, const char* doc) {
    if (m_.has(key)) {
      T v = detail::zero<T>();
      (*this)(key, v, unit, rule & rule::required(), doc);
      paths_.erase(&v);
      o.value = v;
    }
    paths_[&o.value] = m_.path(key);
  }
  template <class E>
  void required_choice(const char* key, E& value, Choices<E> choices, const char* doc) {
    pick(key, value, choices, m_.required<std::string>(key), doc);
  }
  template <class E>
  void choice(const char* key, E& value, Choices<E> choices, const char* doc) {
    pick(key, value, choices, m_.get<std::string>(key, detail::name_of(value, choices)), doc);
  }

 private:
  template <class E>
  void pick(const char* key, E& value, Choices<E> choices, const std::string& given, const char* /*doc*/) {
    std::vector<std::string> names;
    for (const auto& c : choices) names.push_back(c.first);
    const std::string name = one_of(m_, key, given, names);
    for (const auto& c : choices)
      if (name == c.first) value = c.second;
    paths_[&value] = m_.path(key);
  }

 public:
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
  // A section whose rules hold on its defaults too, when it is absent (they compare with
  // keys of other sections, visited before it).
  template <class F>
  void checked_section(const char* key, const char* /*doc*/, F&& fields) {
    Loader sub(m_.child_or_empty(key), paths_);
    fields(sub);
  }
  // A step of loading between keys (a preset the later keys refine); not run by the others.
  template <class F>
  void apply(F&& step) {
    step();
  }
  // Whole-struct checks after a section's keys were read: `check(where)` throws
  // std::invalid_argument naming the key under `where` ("station.passivity").
  template <class F>
  void validate(F&& check) {
    const std::string where = m_.path("");
    try {
      check(where.empty() ? where : where.substr(0, where.size() - 1));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(m_.display_name() + ": " + e.what());
    }
  }
  // Keys read only when `condition` holds (those of one kind of entry); the others are left
  // for Map::finish() to reject.
  template <class F>
  void when(bool condition, const char* /*which*/, F&& fields) {
    if (condition) fields(*this);
  }
  // An optional list of mappings, each element filled by fields(visitor, element) in place:
  // a rule may refer to a member of an element before it.
  template <class T, class F>
  void list(const char* key, std::vector<T>& out, const char* /*doc*/, F&& fields) {
    fill(m_.optional_list(key), key, out, fields);
  }
  template <class T, class F>
  void required_list(const char* key, std::vector<T>& out, const char* /*doc*/, F&& fields) {
    fill(m_.list(key), key, out, fields);
  }

 private:
  template <class T, class F>
  void fill(const std::vector<Map>& items, const char* key, std::vector<T>& out, F& fields) {
    paths_[&out] = m_.path(key);
    out.reserve(out.size() + items.size());
    for (const Map& item : items) {
      T& element = out.emplace_back();
      Loader sub(item, paths_);
      fields(sub, element);
    }
  }

  Map m_;  // a handle: copies share the mapping and what was read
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
  const FieldPaths& paths() const { return paths_; }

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
  void operator()(const char* key, DurationMs n, const char* unit, const Rule& rule, const char* doc) {
    rows_.push_back({prefix_ + key, "number", format_number(detail::to_ms(n.d)), unit,
                     rule_text(detail::duration_rule() & rule), doc});
  }
  void operator()(const char* key, OptionalDurationMs n, const char* unit, const Rule& rule, const char* doc) {
    rows_.push_back({prefix_ + key, "number", n.d ? format_number(detail::to_ms(*n.d)) : "0", unit,
                     rule_text(detail::duration_rule() & rule) + " (0: none)", doc});
  }
  template <class T>
  void operator()(const char* key, Optional<T> o, const char* unit, const Rule& rule, const char* doc) {
    T v = detail::zero<T>();
    (*this)(key, v, unit, rule, doc);
    paths_.erase(&v);
    paths_[&o.value] = prefix_ + key;
    rows_.back().default_value = "";
    rows_.back().rule = rows_.back().rule.empty() ? "optional" : "optional, " + rows_.back().rule;
  }
  template <class E>
  void required_choice(const char* key, E& value, Choices<E> choices, const char* doc) {
    choice(key, value, choices, doc);
    rows_.back().default_value = "";
    rows_.back().rule = "required, " + rows_.back().rule;
  }
  template <class E>
  void choice(const char* key, E& value, Choices<E> choices, const char* doc) {
    std::string names;
    for (const auto& c : choices) names += (names.empty() ? "" : " \\| ") + std::string(c.first);
    rows_.push_back({prefix_ + key, "choice", detail::name_of(value, choices), "", "one of " + names, doc});
    paths_[&value] = prefix_ + key;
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
  template <class F>
  void checked_section(const char* key, const char* doc, F&& fields) {
    section(key, doc, fields);
  }
  template <class F>
  void validate(F&&) {}
  template <class F>
  void apply(F&&) {}
  // Every key, each marked with the entries it belongs to.
  template <class F>
  void when(bool /*condition*/, const char* which, F&& fields) {
    const std::size_t first = rows_.size();
    fields(*this);
    for (std::size_t i = first; i < rows_.size(); ++i) rows_[i].doc += std::string(" (") + which + ")";
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& out, const char* doc, F&& fields) {
    list_rows(key, out, "", doc, fields);
  }
  template <class T, class F>
  void required_list(const char* key, std::vector<T>& out, const char* doc, F&& fields) {
    list_rows(key, out, "required", doc, fields);
  }

 private:
  template <class T, class F>
  void list_rows(const char* key, std::vector<T>& out, const char* rule, const char* doc, F& fields) {
    paths_[&out] = prefix_ + key;
    rows_.push_back({prefix_ + key, "list", "[]", "", rule, doc});
    T element{};
    Documenter sub(prefix_ + key + "[i].", rows_, paths_);
    fields(sub, element);
  }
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
    else if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>) return "lists of numbers";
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
    } else if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>) {
      return v.empty() ? "[]" : "[...]";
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
  void operator()(const char*, DurationMs, const char*, const Rule&, const char*) {}
  void operator()(const char*, OptionalDurationMs, const char*, const Rule&, const char*) {}
  template <class T>
  void operator()(const char*, Optional<T>, const char*, const Rule&, const char*) {}
  const FieldPaths& paths() const { return paths_; }
  template <class E>
  void choice(const char*, E&, Choices<E>, const char*) {}
  template <class E>
  void required_choice(const char*, E&, Choices<E>, const char*) {}
  template <class F>
  void section(const char*, const char*, F&&) {}
  template <class F>
  void required_section(const char*, const char*, F&&) {}
  template <class F>
  void checked_section(const char*, const char*, F&&) {}
  template <class F>
  void validate(F&&) {}
  template <class F>
  void apply(F&&) {}
  template <class F>
  void when(bool condition, const char*, F&& fields) {
    if (condition) fields(*this);
  }
  template <class T, class F>
  void list(const char*, std::vector<T>&, const char*, F&&) {}
  template <class T, class F>
  void required_list(const char*, std::vector<T>&, const char*, F&&) {}

 private:
  std::vector<std::pair<std::string, std::vector<double>>>& out_;
  FieldPaths paths_;  // none: the collector runs no checks
};

// Reads `s` from `m` through `fields(Loader&, S&)` (found by argument-dependent lookup, or
// given). Keys of `m` that the list does not name are left for Map::finish() to reject.
// Returns where each member visited sits, for checks after loading (Map::fail_path).
template <class S, class F>
FieldPaths read(const Map& m, S& s, F&& fields) {
  FieldPaths paths;
  Loader v(m, paths);
  fields(v, s);
  return paths;
}

// The rows `fields(documenter)` lists, keys under `prefix` ("rate_control."); the defaults
// shown are those of the structs it visits.
template <class F>
std::vector<FieldDoc> document(const std::string& prefix, F&& fields) {
  std::vector<FieldDoc> rows;
  FieldPaths paths;
  Documenter v(prefix, rows, paths);
  fields(v);
  return rows;
}

// Where each member `fields(documenter)` visits sits, keys under `prefix` ("link.impair."):
// the names a check written beside the list gives in its messages. The members of a list's
// elements are not among them (ask for each element with its own prefix).
template <class F>
FieldPaths paths_of(const std::string& prefix, F&& fields) {
  std::vector<FieldDoc> rows;
  FieldPaths paths;
  Documenter v(prefix, rows, paths);
  fields(v);
  return paths;
}

// Markdown: one table of every row, for docs/config.md.
std::string markdown_table(const std::vector<FieldDoc>& rows);

}  // namespace teleop::config
