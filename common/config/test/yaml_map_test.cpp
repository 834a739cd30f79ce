#include <gtest/gtest.h>

#include "config/yaml_map.hpp"

namespace teleop::config {
namespace {

// Runs `load` on `yaml` and returns the ConfigError message ("" if none).
template <class F>
std::string error_of(const std::string& yaml, F load) {
  try {
    const Map m = Map::from_string(yaml, "station.yaml");
    load(m);
    m.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

struct Loop {
  double rate_hz = 1000;
  bool lock_memory = false;
};

Loop load_loop(const Map& root) {
  Loop l;
  const Map loop = root.child("loop");
  l.rate_hz = positive(loop, "rate_hz", loop.required<double>("rate_hz"));
  l.lock_memory = loop.get<bool>("lock_memory", l.lock_memory);
  return l;
}

TEST(YamlMap, ReadsValuesAndDefaults) {
  const Map m = Map::from_string("loop: {rate_hz: 500}\n", "station.yaml");
  const Loop l = load_loop(m);
  m.finish();
  EXPECT_EQ(l.rate_hz, 500);
  EXPECT_FALSE(l.lock_memory);
}

TEST(YamlMap, UnknownKeyIsNamedWithItsPath) {
  EXPECT_EQ(error_of("loop: {rate_hz: 500, rat_hz: 3}\n", load_loop),
            "station.yaml: unknown key 'loop.rat_hz' (did you mean 'loop.rate_hz'?)");
  EXPECT_EQ(error_of("loop: {rate_hz: 500}\nextra: 1\n", load_loop),
            "station.yaml: unknown key 'extra'");
}

TEST(YamlMap, MissingKeyIsNamed) {
  EXPECT_EQ(error_of("loop: {lock_memory: true}\n", load_loop),
            "station.yaml: missing required key 'loop.rate_hz'");
  EXPECT_EQ(error_of("other: 1\n", load_loop), "station.yaml: missing required key 'loop'");
}

TEST(YamlMap, BadTypeNamesValueAndRule) {
  EXPECT_EQ(error_of("loop: {rate_hz: fast}\n", load_loop),
            "station.yaml: 'loop.rate_hz' = 'fast' must be a number");
  EXPECT_EQ(error_of("loop: {rate_hz: 5, lock_memory: yes}\n", load_loop),
            "station.yaml: 'loop.lock_memory' = 'yes' must be true or false");
  EXPECT_EQ(error_of("loop: {rate_hz: [1, 2]}\n", load_loop),
            "station.yaml: 'loop.rate_hz' = a list must be a number");
}

TEST(YamlMap, OutOfRangeNamesValueAndRule) {
  EXPECT_EQ(error_of("loop: {rate_hz: 0}\n", load_loop),
            "station.yaml: 'loop.rate_hz' = 0 must be > 0");
  EXPECT_EQ(error_of("loop: {rate_hz: -2.5}\n", load_loop),
            "station.yaml: 'loop.rate_hz' = -2.5 must be > 0");
}

TEST(YamlMap, NonFiniteNumbersAreRejected) {
  EXPECT_EQ(error_of("loop: {rate_hz: .nan}\n", load_loop),
            "station.yaml: 'loop.rate_hz' = '.nan' must be a number");
}

TEST(YamlMap, VectorsHaveExactSize) {
  auto load = [](const Map& m) { m.required_vector("K", 6); };
  EXPECT_EQ(error_of("K: [1, 2, 3]\n", load),
            "station.yaml: 'K' = a list of 3 must have exactly 6 numbers");
  EXPECT_EQ(error_of("K: [1, 2, 3, 4, 5, x]\n", load),
            "station.yaml: 'K' = a list must be a list of numbers");
  EXPECT_EQ(error_of("K: [1, 2, 3, 4, 5, 6]\n", load), "");
}

TEST(YamlMap, ListsOfMapsNameTheirIndex) {
  auto load = [](const Map& m) {
    for (const Map& seg : m.list("segments")) {
      const int axis = seg.required<int>("axis");
      seg.check("axis", axis >= 0 && axis <= 5, axis, "must be in 0..5");
    }
  };
  EXPECT_EQ(error_of("segments: [{axis: 1}, {axis: 7}]\n", load),
            "station.yaml: 'segments[1].axis' = 7 must be in 0..5");
  EXPECT_EQ(error_of("segments: [{axis: 1, bad: 2}]\n", load),
            "station.yaml: unknown key 'segments[0].bad'");
}

TEST(YamlMap, OneOfListsTheChoices) {
  auto load = [](const Map& m) { one_of(m, "mode", m.required<std::string>("mode"), {"a", "b"}); };
  EXPECT_EQ(error_of("mode: c\n", load), "station.yaml: 'mode' = 'c' must be one of a | b");
}

TEST(YamlMap, SyntaxErrorNamesTheLine) {
  const std::string msg = error_of("loop:\n  rate_hz: [1,\n", load_loop);
  EXPECT_EQ(msg.rfind("station.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos) << msg;
}

// Found by fuzzing: a list used as a key escaped as a yaml-cpp exception.
TEST(YamlMap, NonScalarKeysAreRejectedWithTheirPlace) {
  auto none = [](const Map&) {};
  EXPECT_EQ(error_of("[a, b]: 1\n", none),
            "station.yaml: a key of the top level is a list, keys must be plain names");
  auto child = [](const Map& m) { m.child("dds"); };
  EXPECT_EQ(error_of("dds:\n  [1]: 2\n", child),
            "station.yaml: a key of 'dds' is a list, keys must be plain names");
}

TEST(YamlMap, MissingFileIsNamed) {
  try {
    Map::load_file("/nonexistent/station.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/station.yaml: cannot open config file");
  }
}

TEST(YamlMap, IntegersAreChecked) {
  auto load = [](const Map& m) { m.required<std::uint32_t>("id"); };
  EXPECT_EQ(error_of("id: -1\n", load),
            "station.yaml: 'id' = '-1' must be a non-negative integer (32 bit)");
  EXPECT_EQ(error_of("id: 1.5\n", load),
            "station.yaml: 'id' = '1.5' must be a non-negative integer (32 bit)");
  EXPECT_EQ(error_of("id: 4294967296\n", load),
            "station.yaml: 'id' = '4294967296' must be a non-negative integer (32 bit)");
}

TEST(YamlMap, TyposAreNamedWithTheClosestKnownKey) {
  // An optional key the loader asked for but the file does not have: the typo is unknown.
  EXPECT_EQ(error_of("loop: {rate_hz: 5, lock_memroy: true}\n", load_loop),
            "station.yaml: unknown key 'loop.lock_memroy' (did you mean 'loop.lock_memory'?)");
  // A required key: the missing key points at the typo that is there instead.
  auto id = [](const Map& m) { m.required<std::uint32_t>("vehicle_id"); };
  EXPECT_EQ(error_of("vehicle_idd: 1\n", id),
            "station.yaml: missing required key 'vehicle_id' (there is an unknown key 'vehicle_idd': a typo?)");
  // Nothing close: no suggestion.
  EXPECT_EQ(error_of("loop: {rate_hz: 5}\nzzz: 1\n", load_loop), "station.yaml: unknown key 'zzz'");
}

TEST(YamlMap, OverlaysOverrideWhatTheyNameAndKeepTheRest) {
  const Map m = Map::from_layers({{"base.yaml", "loop: {rate_hz: 500, lock_memory: true}\nlist: [1, 2]\n"},
                                  {"fast.yaml", "loop: {rate_hz: 2000}\nlist: [3]\n"}});
  const Loop l = load_loop(m);
  EXPECT_EQ(m.get<std::vector<double>>("list", {}), std::vector<double>{3});  // lists are replaced
  m.finish();
  EXPECT_EQ(l.rate_hz, 2000);
  EXPECT_TRUE(l.lock_memory);  // kept from the base
}

TEST(YamlMap, OverlayErrorsNameTheOverlayFile) {
  auto load = [](const std::string& overlay) {
    try {
      const Map m = Map::from_layers({{"base.yaml", "loop: {rate_hz: 500}\n"}, {"over.yaml", overlay}});
      load_loop(m);
      m.finish();
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(load("loop: {rate_hz: 0}\n"), "over.yaml: 'loop.rate_hz' = 0 must be > 0");
  EXPECT_EQ(load("loop: {rate_hzz: 1}\n"), "over.yaml: unknown key 'loop.rate_hzz' (did you mean 'loop.rate_hz'?)");
  EXPECT_EQ(load("loop: {rate_hz: 600}\nextra: {a: 1}\n"), "over.yaml: unknown key 'extra'");
  EXPECT_EQ(load(""), "");
}

TEST(YamlMap, SubtreesAsTextAndFlattened) {
  const Map m = Map::from_string("driver: {port: /dev/x, gains: [1, 2]}\nother: {a: 1}\n", "s.yaml");
  const Map again = Map::from_string(m.yaml_text("driver"), "driver");
  EXPECT_EQ(again.required<std::string>("port"), "/dev/x");
  m.ignore("other");
  EXPECT_NO_THROW(m.finish());  // yaml_text and ignore mark their subtrees read
  const auto flat = m.flatten();
  ASSERT_EQ(flat.size(), 3u);
  EXPECT_EQ(flat[0], (std::pair<std::string, std::string>{"driver.port", "/dev/x"}));
  EXPECT_EQ(flat[1], (std::pair<std::string, std::string>{"driver.gains", "[1, 2]"}));
  EXPECT_EQ(flat[2], (std::pair<std::string, std::string>{"other.a", "1"}));
}

}  // namespace
}  // namespace teleop::config
