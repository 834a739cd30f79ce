#pragma once
// Strict YAML loading into plain structs.
//
// A Map is a view of one YAML mapping that remembers which keys were read. After a config
// struct is filled, `finish()` on the root rejects every key nobody read, recursively, so a
// typo is an error instead of a silently ignored setting. Every message names the file, the
// full key path, the value and the rule:
//
//   station.yaml: unknown key 'loop.rat_hz'
//   station.yaml: missing required key 'dds.vendor'
//   station.yaml: 'loop.rate_hz' = 'fast' must be a number
//   station.yaml: 'loop.rate_hz' = 0 must be > 0
//
// yaml-cpp stays private to this module.

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace teleop::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Map {
 public:
  // `display_name` prefixes every message (usually the file's base name).
  static Map load_file(const std::string& path);
  // Layered configs: `paths[0]` is the base, each later file overrides what it names (mappings
  // merge key by key, scalars and lists are replaced). Every message names the file a value
  // came from; an overlay key that no loader reads fails at finish() like any unknown key.
  static Map load_files(const std::vector<std::string>& paths);
  // The same for texts (display names given), e.g. a base file plus a suite's named overrides.
  static Map from_layers(const std::vector<std::pair<std::string, std::string>>& name_and_yaml);
  static Map from_string(const std::string& yaml, const std::string& display_name);

  // Supported T: bool, int, std::int64_t, std::uint32_t, std::uint64_t, double, std::string,
  // std::vector<double>, std::vector<std::string>, std::vector<std::vector<double>>.
  template <class T>
  T required(const std::string& key) const;
  template <class T>
  T get(const std::string& key, const T& default_value) const;
  // A list of exactly `size` numbers (e.g. a 6-vector diagonal).
  std::vector<double> required_vector(const std::string& key, std::size_t size) const;
  std::vector<double> get_vector(const std::string& key, const std::vector<double>& default_value) const;

  bool has(const std::string& key) const;
  // True if `key` holds a mapping (e.g. an inline section where a file name may also stand).
  bool is_mapping(const std::string& key) const;
  // The keys of this mapping in file order (for maps whose keys are data, not names).
  std::vector<std::string> keys() const;
  // The subtree under `key` as YAML text (a driver's own config passed through); marks it read.
  std::string yaml_text(const std::string& key) const;
  // Marks `key` read without looking inside (the section of a backend that is not selected).
  void ignore(const std::string& key) const;
  // Every scalar or list under this map as (dotted path, text), in file order; for comparing
  // the parameters a run used with a deployed file.
  std::vector<std::pair<std::string, std::string>> flatten() const;
  // Nested mappings; child().finish() is covered by the root's finish().
  Map child(const std::string& key) const;
  std::optional<Map> optional_child(const std::string& key) const;
  // child(key) when present, else an empty mapping at that path (its defaults can be checked
  // and named like read values).
  Map child_or_empty(const std::string& key) const;
  // A list of mappings, e.g. scenario segments; elements are named 'key[i]'.
  std::vector<Map> list(const std::string& key) const;
  // Fails unless the key is absent or a list; with it, the same as list().
  std::vector<Map> optional_list(const std::string& key) const;

  // Throws ConfigError for the first key that was never read (depth first, file order),
  // suggesting the closest key the loader asked for ("did you mean 'vehicle_id'?").
  void finish() const;

  // Rule helpers: fail with "<file>: '<path>' = <value> <rule>" when !ok.
  void check(const std::string& key, bool ok, double value, const std::string& rule) const;
  void check(const std::string& key, bool ok, const std::string& value,
             const std::string& rule) const;
  [[noreturn]] void fail(const std::string& key, const std::string& value_text,
                         const std::string& rule) const;
  // The same for a full dotted path ("dds.max_pairs"), e.g. one config::read() returned.
  [[noreturn]] void fail_path(const std::string& full_path, const std::string& value_text,
                              const std::string& rule) const;

  // "station.yaml", and the dotted path of this map ("" for the root, "dds." for a child).
  const std::string& display_name() const;
  std::string path(const std::string& key) const;

  struct Impl;
  explicit Map(std::shared_ptr<Impl> impl);

 private:
  std::shared_ptr<Impl> impl_;
};

// Shortest text that reads back as the same double: 0, 2.5, 1e-06.
std::string format_number(double v);

// Common rules, so messages read the same everywhere.
template <class T>
T positive(const Map& m, const std::string& key, T value) {
  m.check(key, value > T(0), static_cast<double>(value), "must be > 0");
  return value;
}
template <class T>
T non_negative(const Map& m, const std::string& key, T value) {
  m.check(key, value >= T(0), static_cast<double>(value), "must be >= 0");
  return value;
}
template <class T>
T in_range(const Map& m, const std::string& key, T value, T lo, T hi) {
  m.check(key, value >= lo && value <= hi, static_cast<double>(value),
          "must be in [" + format_number(static_cast<double>(lo)) + ", " +
              format_number(static_cast<double>(hi)) + "]");
  return value;
}
// Picks one of `choices` (a string key); the rule lists them: "must be one of a | b | c".
std::string one_of(const Map& m, const std::string& key, const std::string& value,
                   const std::vector<std::string>& choices);

}  // namespace teleop::config
