#include "config/yaml_map.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

namespace teleop::config {

struct Map::Impl {
  YAML::Node node;
  std::string file;    // display name
  std::string prefix;  // "dds." etc.
  mutable std::vector<std::string> used;
  mutable std::vector<std::string> asked;  // every key a loader looked for, present or not
  // Layered configs: dotted path -> the overlay file that set it (absent: `file`).
  std::shared_ptr<const std::map<std::string, std::string>> origins;
  mutable std::map<std::string, std::shared_ptr<Impl>> children;  // key -> child (maps)
  mutable std::map<std::string, std::vector<std::shared_ptr<Impl>>> lists;

  void mark(const std::string& key) const { add_once(used, key); }
  void ask(const std::string& key) const { add_once(asked, key); }
  static void add_once(std::vector<std::string>& keys, const std::string& key) {
    for (const auto& k : keys)
      if (k == key) return;
    keys.push_back(key);
  }
  // The file the value at `full_path` came from: the nearest overlay that set it or a parent.
  const std::string& file_of(std::string full_path) const {
    if (origins) {
      for (;;) {
        if (auto it = origins->find(full_path); it != origins->end()) return it->second;
        const auto dot = full_path.find_last_of('.');
        if (dot == std::string::npos) break;
        full_path.resize(dot);
      }
    }
    return file;
  }
  std::shared_ptr<Impl> make_child(const YAML::Node& n, const std::string& child_prefix) const {
    auto c = std::make_shared<Impl>();
    c->node = n;
    c->file = file;
    c->prefix = child_prefix;
    c->origins = origins;
    return c;
  }
};

namespace {

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "null";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

// The candidate closest to `key` if it is close enough to be a typo, else "".
std::string closest(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(key, c);
    if (c != key && d < best_d) best = c, best_d = d;
  }
  return best;
}

std::string quoted(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  return scalar_text(n);
}

}  // namespace

std::string format_number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);  // shortest round-trip form
  return std::string(buf, res.ptr);
}

Map::Map(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

Map Map::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), base_name(path));
}

Map Map::from_string(const std::string& yaml, const std::string& display_name) {
  auto impl = std::make_shared<Impl>();
  impl->file = display_name;
  try {
    impl->node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ConfigError(display_name + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
  if (impl->node.IsNull()) impl->node = YAML::Node(YAML::NodeType::Map);
  if (!impl->node.IsMap()) throw ConfigError(display_name + ": top level must be a mapping");
  return Map(impl);
}

const std::string& Map::display_name() const { return impl_->file; }
std::string Map::path(const std::string& key) const { return impl_->prefix + key; }

void Map::fail(const std::string& key, const std::string& value_text,
               const std::string& rule) const {
  throw ConfigError(impl_->file_of(path(key)) + ": '" + path(key) + "' = " + value_text + " " + rule);
}

void Map::fail_path(const std::string& full_path, const std::string& value_text,
                    const std::string& rule) const {
  throw ConfigError(impl_->file_of(full_path) + ": '" + full_path + "' = " + value_text + " " + rule);
}

namespace {

[[noreturn]] void missing(const Map::Impl& m, const std::string& key) {
  std::vector<std::string> unread;
  for (const auto& kv : m.node)
    if (kv.first.IsScalar()) unread.push_back(kv.first.Scalar());
  const std::string near = closest(key, unread);
  throw ConfigError(m.file + ": missing required key '" + m.prefix + key + "'" +
                    (near.empty() ? "" : " (there is an unknown key '" + m.prefix + near + "': a typo?)"));
}

}  // namespace

void Map::check(const std::string& key, bool ok, double value, const std::string& rule) const {
  if (!ok) fail(key, format_number(value), rule);
}

void Map::check(const std::string& key, bool ok, const std::string& value,
                const std::string& rule) const {
  if (!ok) fail(key, "'" + value + "'", rule);
}

bool Map::has(const std::string& key) const {
  impl_->ask(key);
  const YAML::Node n = impl_->node[key];
  return n.IsDefined();
}

namespace {

template <class T>
struct Decoder;

template <>
struct Decoder<double> {
  static constexpr const char* kRule = "must be a number";
  static bool decode(const YAML::Node& n, double& out) {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    if (s == ".nan" || s == ".inf" || s == "-.inf") return false;  // configs are finite
    try {
      std::size_t used = 0;
      out = std::stod(s, &used);
      return used == s.size() && std::isfinite(out);
    } catch (...) {
      return false;
    }
  }
};

template <class Int>
bool decode_integer(const YAML::Node& n, Int& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  try {
    std::size_t used = 0;
    if (std::numeric_limits<Int>::is_signed) {
      const long long v = std::stoll(s, &used, 10);
      if (used != s.size() || v < static_cast<long long>(std::numeric_limits<Int>::min()) ||
          v > static_cast<long long>(std::numeric_limits<Int>::max()))
        return false;
      out = static_cast<Int>(v);
    } else {
      if (!s.empty() && s[0] == '-') return false;
      const unsigned long long v = std::stoull(s, &used, 10);
      if (used != s.size() || v > static_cast<unsigned long long>(std::numeric_limits<Int>::max()))
        return false;
      out = static_cast<Int>(v);
    }
    return true;
  } catch (...) {
    return false;
  }
}

template <>
struct Decoder<int> {
  static constexpr const char* kRule = "must be an integer";
  static bool decode(const YAML::Node& n, int& out) { return decode_integer(n, out); }
};
template <>
struct Decoder<std::int64_t> {
  static constexpr const char* kRule = "must be an integer";
  static bool decode(const YAML::Node& n, std::int64_t& out) { return decode_integer(n, out); }
};
template <>
struct Decoder<std::uint32_t> {
  static constexpr const char* kRule = "must be a non-negative integer (32 bit)";
  static bool decode(const YAML::Node& n, std::uint32_t& out) { return decode_integer(n, out); }
};
template <>
struct Decoder<std::uint64_t> {
  static constexpr const char* kRule = "must be a non-negative integer";
  static bool decode(const YAML::Node& n, std::uint64_t& out) { return decode_integer(n, out); }
};
template <>
struct Decoder<bool> {
  static constexpr const char* kRule = "must be true or false";
  static bool decode(const YAML::Node& n, bool& out) {
    if (!n.IsScalar()) return false;
    const std::string& s = n.Scalar();
    if (s == "true") return out = true, true;
    if (s == "false") return out = false, true;
    return false;
  }
};
template <>
struct Decoder<std::string> {
  static constexpr const char* kRule = "must be a string";
  static bool decode(const YAML::Node& n, std::string& out) {
    if (!n.IsScalar()) return false;
    out = n.Scalar();
    return true;
  }
};
template <class E>
struct Decoder<std::vector<E>> {
  static constexpr const char* kRule = "must be a list";
  static bool decode(const YAML::Node& n, std::vector<E>& out) {
    if (!n.IsSequence()) return false;
    out.clear();
    for (const auto& item : n) {
      E e{};
      if (!Decoder<E>::decode(item, e)) return false;
      out.push_back(e);
    }
    return true;
  }
};

template <class T>
const char* rule_of() {
  if constexpr (std::is_same_v<T, std::vector<double>>) return "must be a list of numbers";
  if constexpr (std::is_same_v<T, std::vector<std::string>>) return "must be a list of strings";
  if constexpr (std::is_same_v<T, std::vector<std::vector<double>>>) return "must be a list of lists of numbers";
  return Decoder<T>::kRule;
}

}  // namespace

template <class T>
T Map::required(const std::string& key) const {
  impl_->ask(key);
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined() || n.IsNull()) missing(*impl_, key);
  impl_->mark(key);
  T out{};
  if (!Decoder<T>::decode(n, out)) fail(key, quoted(n), rule_of<T>());
  return out;
}

template <class T>
T Map::get(const std::string& key, const T& default_value) const {
  impl_->ask(key);
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined()) return default_value;
  impl_->mark(key);
  if (n.IsNull()) return default_value;
  T out{};
  if (!Decoder<T>::decode(n, out)) fail(key, quoted(n), rule_of<T>());
  return out;
}

#define TELEOP_CONFIG_INSTANTIATE(T)                     \
  template T Map::required<T>(const std::string&) const; \
  template T Map::get<T>(const std::string&, const T&) const;
TELEOP_CONFIG_INSTANTIATE(bool)
TELEOP_CONFIG_INSTANTIATE(int)
TELEOP_CONFIG_INSTANTIATE(std::int64_t)
TELEOP_CONFIG_INSTANTIATE(std::uint32_t)
TELEOP_CONFIG_INSTANTIATE(std::uint64_t)
TELEOP_CONFIG_INSTANTIATE(double)
TELEOP_CONFIG_INSTANTIATE(std::string)
TELEOP_CONFIG_INSTANTIATE(std::vector<double>)
TELEOP_CONFIG_INSTANTIATE(std::vector<std::string>)
TELEOP_CONFIG_INSTANTIATE(std::vector<std::vector<double>>)
#undef TELEOP_CONFIG_INSTANTIATE

std::vector<double> Map::required_vector(const std::string& key, std::size_t size) const {
  auto v = required<std::vector<double>>(key);
  if (v.size() != size)
    fail(key, "a list of " + std::to_string(v.size()),
         "must have exactly " + std::to_string(size) + " numbers");
  return v;
}

std::vector<double> Map::get_vector(const std::string& key,
                                    const std::vector<double>& default_value) const {
  if (!has(key)) return default_value;
  return required_vector(key, default_value.size());
}

Map Map::child(const std::string& key) const {
  impl_->ask(key);
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined() || n.IsNull()) missing(*impl_, key);
  if (!n.IsMap()) fail(key, quoted(n), "must be a mapping");
  impl_->mark(key);
  auto& slot = impl_->children[key];
  if (!slot) slot = impl_->make_child(n, path(key) + ".");
  return Map(slot);
}

std::optional<Map> Map::optional_child(const std::string& key) const {
  impl_->ask(key);
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined()) return std::nullopt;
  if (n.IsNull()) {
    impl_->mark(key);
    return std::nullopt;
  }
  return child(key);
}

Map Map::child_or_empty(const std::string& key) const {
  if (const auto c = optional_child(key)) return *c;
  return Map(impl_->make_child(YAML::Node(YAML::NodeType::Map), path(key) + "."));
}

std::vector<Map> Map::list(const std::string& key) const {
  impl_->ask(key);
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined() || n.IsNull()) missing(*impl_, key);
  if (!n.IsSequence()) fail(key, quoted(n), "must be a list");
  impl_->mark(key);
  auto& slots = impl_->lists[key];
  if (slots.empty()) {
    std::size_t i = 0;
    for (YAML::const_iterator it = n.begin(); it != n.end(); ++it) {
      const YAML::Node item = *it;
      const std::string name = path(key) + "[" + std::to_string(i++) + "]";
      if (!item.IsMap())
        throw ConfigError(impl_->file_of(name) + ": '" + name + "' = " + quoted(item) +
                          " must be a mapping");
      slots.push_back(impl_->make_child(YAML::Node(item), name + "."));
    }
  }
  std::vector<Map> out;
  for (const auto& s : slots) out.emplace_back(s);
  return out;
}

std::vector<Map> Map::optional_list(const std::string& key) const {
  impl_->ask(key);
  if (!impl_->node[key].IsDefined()) return {};
  return list(key);
}

void Map::finish() const {
  for (const auto& kv : impl_->node) {
    if (!kv.first.IsScalar()) {
      const std::string where = impl_->prefix.empty() ? "the top level" : "'" + impl_->prefix.substr(0, impl_->prefix.size() - 1) + "'";
      throw ConfigError(impl_->file + ": a key of " + where + " is " + scalar_text(kv.first) +
                        ", keys must be plain names");
    }
    const std::string key = kv.first.Scalar();
    bool read = false;
    for (const auto& k : impl_->used) read = read || k == key;
    if (!read) {
      const std::string near = closest(key, impl_->asked);
      throw ConfigError(impl_->file_of(path(key)) + ": unknown key '" + path(key) + "'" +
                        (near.empty() ? "" : " (did you mean '" + path(near) + "'?)"));
    }
    if (auto it = impl_->children.find(key); it != impl_->children.end()) Map(it->second).finish();
    if (auto it = impl_->lists.find(key); it != impl_->lists.end())
      for (const auto& item : it->second) Map(item).finish();
  }
}

std::string Map::yaml_text(const std::string& key) const {
  impl_->ask(key);
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined()) return "";
  impl_->mark(key);
  YAML::Emitter out;
  out << n;
  return out.c_str();
}

void Map::ignore(const std::string& key) const { impl_->mark(key); }

bool Map::is_mapping(const std::string& key) const {
  impl_->ask(key);
  return impl_->node[key].IsMap();
}

std::vector<std::string> Map::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : impl_->node)
    if (kv.first.IsScalar()) out.push_back(kv.first.Scalar());
  return out;
}

namespace {

void flatten_into(const YAML::Node& n, const std::string& path,
                  std::vector<std::pair<std::string, std::string>>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) flatten_into(kv.second, (path.empty() ? "" : path + ".") + kv.first.Scalar(), out);
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << n;
  out.emplace_back(path, e.c_str());
}

// Overlays `over` onto `base` in place, recording in `origins` every path `file` set.
void merge(YAML::Node base, const YAML::Node& over, const std::string& prefix, const std::string& file,
           std::map<std::string, std::string>& origins) {
  for (const auto& kv : over) {
    if (!kv.first.IsScalar()) throw ConfigError(file + ": keys must be plain names");
    const std::string key = kv.first.Scalar();
    const std::string path = prefix + key;
    YAML::Node target = base[key];
    if (target.IsDefined() && target.IsMap() && kv.second.IsMap()) {
      merge(target, kv.second, path + ".", file, origins);
      continue;
    }
    base[key] = YAML::Clone(kv.second);
    origins[path] = file;
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> Map::flatten() const {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string root = impl_->prefix.empty() ? "" : impl_->prefix.substr(0, impl_->prefix.size() - 1);
  flatten_into(impl_->node, root, out);
  return out;
}

Map Map::from_layers(const std::vector<std::pair<std::string, std::string>>& name_and_yaml) {
  if (name_and_yaml.empty()) throw ConfigError("no config file given");
  Map base = from_string(name_and_yaml[0].second, name_and_yaml[0].first);
  auto origins = std::make_shared<std::map<std::string, std::string>>();
  for (std::size_t i = 1; i < name_and_yaml.size(); ++i) {
    const Map over = from_string(name_and_yaml[i].second, name_and_yaml[i].first);
    merge(base.impl_->node, over.impl_->node, "", name_and_yaml[i].first, *origins);
  }
  base.impl_->origins = origins;
  return base;
}

Map Map::load_files(const std::vector<std::string>& paths) {
  std::vector<std::pair<std::string, std::string>> layers;
  for (const auto& p : paths) {
    std::ifstream in(p);
    if (!in) throw ConfigError(p + ": cannot open config file");
    std::stringstream ss;
    ss << in.rdbuf();
    layers.emplace_back(base_name(p), ss.str());
  }
  return from_layers(layers);
}

std::string one_of(const Map& m, const std::string& key, const std::string& value,
                   const std::vector<std::string>& choices) {
  std::string rule = "must be one of ";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (choices[i] == value) return value;
    rule += (i ? " | " : "") + choices[i];
  }
  m.check(key, false, value, rule);
  return value;
}

}  // namespace teleop::config
