#include "config/yaml_map.hpp"

#include <yaml-cpp/yaml.h>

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
  mutable std::map<std::string, std::shared_ptr<Impl>> children;  // key -> child (maps)
  mutable std::map<std::string, std::vector<std::shared_ptr<Impl>>> lists;

  void mark(const std::string& key) const {
    for (const auto& k : used)
      if (k == key) return;
    used.push_back(key);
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
  throw ConfigError(impl_->file + ": '" + path(key) + "' = " + value_text + " " + rule);
}

void Map::check(const std::string& key, bool ok, double value, const std::string& rule) const {
  if (!ok) fail(key, format_number(value), rule);
}

void Map::check(const std::string& key, bool ok, const std::string& value,
                const std::string& rule) const {
  if (!ok) fail(key, "'" + value + "'", rule);
}

bool Map::has(const std::string& key) const {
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
  return Decoder<T>::kRule;
}

}  // namespace

template <class T>
T Map::required(const std::string& key) const {
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined() || n.IsNull())
    throw ConfigError(impl_->file + ": missing required key '" + path(key) + "'");
  impl_->mark(key);
  T out{};
  if (!Decoder<T>::decode(n, out)) fail(key, quoted(n), rule_of<T>());
  return out;
}

template <class T>
T Map::get(const std::string& key, const T& default_value) const {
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
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined() || n.IsNull())
    throw ConfigError(impl_->file + ": missing required key '" + path(key) + "'");
  if (!n.IsMap()) fail(key, quoted(n), "must be a mapping");
  impl_->mark(key);
  auto& slot = impl_->children[key];
  if (!slot) {
    slot = std::make_shared<Impl>();
    slot->node = n;
    slot->file = impl_->file;
    slot->prefix = path(key) + ".";
  }
  return Map(slot);
}

std::optional<Map> Map::optional_child(const std::string& key) const {
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined()) return std::nullopt;
  if (n.IsNull()) {
    impl_->mark(key);
    return std::nullopt;
  }
  return child(key);
}

std::vector<Map> Map::list(const std::string& key) const {
  const YAML::Node n = impl_->node[key];
  if (!n.IsDefined() || n.IsNull())
    throw ConfigError(impl_->file + ": missing required key '" + path(key) + "'");
  if (!n.IsSequence()) fail(key, quoted(n), "must be a list");
  impl_->mark(key);
  auto& slots = impl_->lists[key];
  if (slots.empty()) {
    std::size_t i = 0;
    for (YAML::const_iterator it = n.begin(); it != n.end(); ++it) {
      const YAML::Node item = *it;
      const std::string name = path(key) + "[" + std::to_string(i++) + "]";
      if (!item.IsMap())
        throw ConfigError(impl_->file + ": '" + name + "' = " + quoted(item) +
                          " must be a mapping");
      auto slot = std::make_shared<Impl>();
      slot->node = YAML::Node(item);
      slot->file = impl_->file;
      slot->prefix = name + ".";
      slots.push_back(slot);
    }
  }
  std::vector<Map> out;
  for (const auto& s : slots) out.emplace_back(s);
  return out;
}

std::vector<Map> Map::optional_list(const std::string& key) const {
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
    if (!read) throw ConfigError(impl_->file + ": unknown key '" + path(key) + "'");
    if (auto it = impl_->children.find(key); it != impl_->children.end()) Map(it->second).finish();
    if (auto it = impl_->lists.find(key); it != impl_->lists.end())
      for (const auto& item : it->second) Map(item).finish();
  }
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
