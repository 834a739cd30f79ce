// One parameter list read three ways: the loader, the key reference and the collector see
// the same keys; rules name the key, the value and (for cross-field rules) the other key.
#include <gtest/gtest.h>

#include "config/fields.hpp"

namespace teleop::config {
namespace {

enum class Mode { kOff, kOn };

struct Loop {
  double rate_hz = 1000;
  double timeout_s = 0.1;
  double handover_s = 0.25;
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();
  Mode mode = Mode::kOff;
};

template <class V>
void fields(V& v, Loop& l) {
  v.required_section("loop", "the loop", [&](auto& s) {
    s("rate_hz", l.rate_hz, "Hz", rule::positive(), "loop rate");
    s("timeout_s", l.timeout_s, "s", rule::positive(), "watchdog");
    s.choice("mode", l.mode, {{"off", Mode::kOff}, {"on", Mode::kOn}}, "switch");
  });
  v.checked_section("limits", "checked when absent too", [&](auto& s) {
    s("handover_s", l.handover_s, "s", rule::above(l.timeout_s) & rule::at_most(60.0), "after the watchdog");
    s("gain", l.gain, "-", rule::positive(), "per axis");
  });
}

std::string error_of(const std::string& yaml) {
  try {
    const Map m = Map::from_string(yaml, "station.yaml");
    Loop l;
    read(m, l, [](auto& v, Loop& x) { fields(v, x); });
    m.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Fields, LoadsWhatTheFileSaysAndKeepsDefaultsElsewhere) {
  const Map m = Map::from_string("loop: {rate_hz: 500, mode: on}\nlimits: {gain: [1, 2, 3]}\n", "station.yaml");
  Loop l;
  read(m, l, [](auto& v, Loop& x) { fields(v, x); });
  m.finish();
  EXPECT_EQ(l.rate_hz, 500.0);
  EXPECT_EQ(l.timeout_s, 0.1);
  EXPECT_EQ(l.mode, Mode::kOn);
  EXPECT_EQ(l.gain, Eigen::Vector3d(1, 2, 3));
}

TEST(Fields, ErrorsNameTheKeyTheValueAndTheRule) {
  EXPECT_EQ(error_of("loop: {rate_hz: 0}"), "station.yaml: 'loop.rate_hz' = 0 must be > 0");
  EXPECT_EQ(error_of("loop: {mode: maybe}"), "station.yaml: 'loop.mode' = 'maybe' must be one of off | on");
  EXPECT_EQ(error_of("loop: {}\nlimits: {gain: [1, -2, 3]}"),
            "station.yaml: 'limits.gain' = -2 must be > 0 (entry 1)");
  EXPECT_EQ(error_of("loop: {}\nlimits: {handover_s: 61}"), "station.yaml: 'limits.handover_s' = 61 must be <= 60");
  EXPECT_EQ(error_of("loop: {rat_hz: 1}"), "station.yaml: unknown key 'loop.rat_hz' (did you mean 'loop.rate_hz'?)");
  EXPECT_EQ(error_of("limits: {}"), "station.yaml: missing required key 'loop'");
}

TEST(Fields, ACrossFieldRuleNamesTheOtherKeyAndHoldsOnDefaults) {
  EXPECT_EQ(error_of("loop: {}\nlimits: {handover_s: 0.05}"),
            "station.yaml: 'limits.handover_s' = 0.05 must be > loop.timeout_s");
  // The section is absent, its default breaks the rule against a value the file changed.
  EXPECT_EQ(error_of("loop: {timeout_s: 0.3}"), "station.yaml: 'limits.handover_s' = 0.25 must be > loop.timeout_s");
}

TEST(Fields, TheReferenceListsEveryKeyWithDefaultUnitAndRule) {
  Loop l;
  const auto rows = document("", [&](auto& v) { fields(v, l); });
  std::vector<std::string> paths;
  for (const auto& r : rows) paths.push_back(r.path);
  EXPECT_EQ(paths, (std::vector<std::string>{"loop", "loop.rate_hz", "loop.timeout_s", "loop.mode", "limits",
                                             "limits.handover_s", "limits.gain"}));
  EXPECT_EQ(rows[1].default_value, "1000");
  EXPECT_EQ(rows[1].unit, "Hz");
  EXPECT_EQ(rows[1].rule, "> 0");
  EXPECT_EQ(rows[5].rule, "> loop.timeout_s and <= 60");
  EXPECT_EQ(rows[6].default_value, "[1, 1, 1]");
}

TEST(Fields, TheCollectorWritesTheKeysTheLoaderReads) {
  struct Gains {
    Eigen::Vector3d K = Eigen::Vector3d(1, 2, 3);
  } g;
  std::vector<std::pair<std::string, std::vector<double>>> out;
  Collector c(out);
  auto list = [](auto& v, Gains& x) { v("K", x.K, "N/m", rule::positive(), "stiffness"); };
  list(c, g);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].first, "K");
  EXPECT_EQ(out[0].second, (std::vector<double>{1, 2, 3}));
  // What it wrote loads back.
  Gains back;
  back.K.setZero();
  const Map m = Map::from_string("K: [1, 2, 3]", "over.yaml");
  read(m, back, list);
  EXPECT_EQ(back.K, g.K);
}

}  // namespace
}  // namespace teleop::config
