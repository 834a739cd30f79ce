#include "sim/scenario.hpp"
#include "sim/scenario_fields.hpp"
#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>

namespace teleop::sim {
namespace {

const char* kBase = R"(
name: omni
duration_s: 10
trials: 2
rest_s: 3
intents:
  - {start_s: 1, end_s: 3, kind: hold_displacement, axis: 2, value: 0.05, ramp_s: 0.5}
  - {start_s: 3, end_s: 5, kind: push, direction: [1, 0, 0, 0, 0, 6], value: -2}
  - {start_s: 6, end_s: 7, kind: release}
)";

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "omni.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no error>";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(Scenario, ParsesFields) {
  const Scenario s = parse_scenario(kBase, "omni.yaml");
  EXPECT_EQ(s.name, "omni");
  EXPECT_EQ(s.trials, 2);
  EXPECT_DOUBLE_EQ(s.rest_s, 3.0);
  ASSERT_EQ(s.intents.size(), 3u);
  EXPECT_EQ(s.intents[0].kind, IntentKind::kHoldDisplacement);
  EXPECT_EQ(s.intents[0].axis, 2);
  EXPECT_EQ(s.intents[0].direction, Vec6::Unit(2));
  EXPECT_EQ(s.intents[1].axis, -1);
  EXPECT_DOUBLE_EQ(s.intents[1].target()[5], -12.0);
  EXPECT_EQ(s.intents[2].kind, IntentKind::kRelease);
  EXPECT_DOUBLE_EQ(total_duration_s(s), 23.0);
}

TEST(Scenario, UnknownKeyIsNamed) {
  EXPECT_EQ(error_of(replace(kBase, "ramp_s: 0.5", "ramp: 0.5")),
            "omni.yaml: unknown key 'intents[0].ramp' (did you mean 'intents[0].ramp_s'?)");
  EXPECT_EQ(error_of(std::string(kBase) + "colour: red\n"), "omni.yaml: unknown key 'colour'");
  // A key valid for another kind is still unknown for this one.
  EXPECT_EQ(error_of(replace(kBase, "kind: release", "kind: release, value: 1")),
            "omni.yaml: unknown key 'intents[2].value'");
}

TEST(Scenario, MissingKeyIsNamed) {
  EXPECT_EQ(error_of(replace(kBase, "duration_s: 10\n", "")), "omni.yaml: missing required key 'duration_s'");
  EXPECT_EQ(error_of(replace(kBase, ", value: -2", "")), "omni.yaml: missing required key 'intents[1].value'");
  EXPECT_EQ(error_of(replace(kBase, ", axis: 2", "")),
            "omni.yaml: missing required key 'intents[0].axis' (or 'intents[0].direction')");
  EXPECT_EQ(error_of(replace(kBase, "axis: 2", "axes: 2")),
            "omni.yaml: missing required key 'intents[0].axis' (or 'intents[0].direction')");
}

TEST(Scenario, BadValueIsNamed) {
  EXPECT_EQ(error_of(replace(kBase, "axis: 2", "axis: 7")), "omni.yaml: 'intents[0].axis' = 7 must be in [0, 5]");
  EXPECT_EQ(error_of(replace(kBase, "axis: 2", "axis: 1.5")),
            "omni.yaml: 'intents[0].axis' = '1.5' must be an integer");
  EXPECT_EQ(error_of(replace(kBase, "duration_s: 10", "duration_s: abc")),
            "omni.yaml: 'duration_s' = 'abc' must be a number");
  EXPECT_EQ(error_of(replace(kBase, "duration_s: 10", "duration_s: 0")), "omni.yaml: 'duration_s' = 0 must be > 0");
  EXPECT_EQ(error_of(replace(kBase, "trials: 2", "trials: 0")), "omni.yaml: 'trials' = 0 must be in [1, 1e+05]");
  EXPECT_EQ(error_of(replace(kBase, "kind: push", "kind: shove")),
            "omni.yaml: 'intents[1].kind' = 'shove' must be one of hold_displacement | push | release | multisine");
  EXPECT_EQ(error_of(replace(kBase, "[1, 0, 0, 0, 0, 6]", "[1, 0, 0]")),
            "omni.yaml: 'intents[1].direction' = a list of 3 must have exactly 6 numbers");
  EXPECT_EQ(error_of(replace(kBase, "[1, 0, 0, 0, 0, 6]", "[0, 0, 0, 0, 0, 0]")),
            "omni.yaml: 'intents[1].direction' = [0, 0, 0, 0, 0, 0] must have a non-zero entry");
  EXPECT_EQ(error_of(replace(kBase, "axis: 2", "axis: 2, direction: [1, 0, 0, 0, 0, 0]")),
            "omni.yaml: 'intents[0].direction' = [1, 0, 0, 0, 0, 0] must not be given together with 'intents[0].axis'");
  EXPECT_EQ(error_of(replace(kBase, "value: 0.05", "value: 50")),
            "omni.yaml: 'intents[0].value' = 50 must keep every axis within 1 m / 1 rad of the idle pose");
  EXPECT_EQ(error_of(replace(kBase, "ramp_s: 0.5", "ramp_s: 1.5")),
            "omni.yaml: 'intents[0].ramp_s' = 1.5 must be <= half the intent length (1 s)");
  EXPECT_EQ(error_of(replace(kBase, "start_s: 3, end_s: 5", "start_s: 2, end_s: 5")),
            "omni.yaml: 'intents[1].start_s' = 2 must be >= intents[0].end_s");
  EXPECT_EQ(error_of(replace(kBase, "start_s: 3, end_s: 5", "start_s: 3, end_s: 3")),
            "omni.yaml: 'intents[1].end_s' = 3 must be > intents[1].start_s");
  EXPECT_EQ(error_of(replace(kBase, "start_s: 6, end_s: 7", "start_s: 6, end_s: 11")),
            "omni.yaml: 'intents[2].end_s' = 11 must be <= duration_s");
  EXPECT_EQ(error_of(replace(kBase, "value: -2", "value: .nan")),
            "omni.yaml: 'intents[1].value' = '.nan' must be a number");
}

// The key reference (docs/config.md) lists the keys the loader reads, from the same list:
// every kind's keys, each marked with its kinds.
TEST(Scenario, TheReferenceListsTheKeysTheLoaderReads) {
  Scenario defaults;
  std::map<std::string, std::string> doc;
  for (const auto& r : config::document("", [&](auto& v) { fields(v, defaults); })) doc[r.path] = r.doc + " | " + r.rule;
  for (const char* key : {"name", "duration_s", "trials", "rest_s", "intents", "intents[i].kind", "intents[i].start_s",
                          "intents[i].end_s", "intents[i].ramp_s", "intents[i].axis", "intents[i].direction",
                          "intents[i].value", "intents[i].signal", "intents[i].amplitudes", "intents[i].frequencies_hz"})
    EXPECT_EQ(doc.count(key), 1u) << key;
  EXPECT_EQ(doc.size(), 15u);
  EXPECT_NE(doc["intents[i].axis"].find("(hold_displacement, push) | optional, in [0, 5]"), std::string::npos)
      << doc["intents[i].axis"];
  EXPECT_NE(doc["intents[i].end_s"].find("required, > intents[i].start_s and <= duration_s"), std::string::npos)
      << doc["intents[i].end_s"];
}

TEST(Scenario, TheWorldIsNotTheOperatorsAnyMore) {
  // Worlds live in the vehicle's configuration (sim/world.hpp): a scenario refuses them.
  const std::string with_world = std::string(kBase) + "world: {tool: {r_ST_S: [0.5, 0, 0]}}\n";
  EXPECT_NE(error_of(with_world).find("'world'"), std::string::npos) << error_of(with_world);
}

TEST(Scenario, SyntaxErrorNamesLine) {
  const std::string msg = error_of("name: x\nduration_s: [1, 2\n");
  EXPECT_EQ(msg.rfind("omni.yaml:3: YAML syntax error", 0), 0u) << msg;
}

TEST(Scenario, MissingFileIsNamed) {
  try {
    load_scenario("/nonexistent/omni.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/omni.yaml: cannot open scenario file");
  }
}

TEST(Scenario, TrialsRestsAndActiveIntent) {
  const Scenario s = parse_scenario(kBase, "omni.yaml");
  EXPECT_EQ(active_intent(s, 0.5), nullptr);
  EXPECT_EQ(active_intent(s, 1.0), &s.intents[0]);
  EXPECT_EQ(active_intent(s, 2.999), &s.intents[0]);
  EXPECT_EQ(active_intent(s, 3.0), &s.intents[1]);
  EXPECT_EQ(active_intent(s, 5.5), nullptr);
  EXPECT_EQ(active_intent(s, 11.0), nullptr);  // resting after trial 0
  EXPECT_TRUE(trial_time(s, 11.0).resting);
  const TrialTime tt = trial_time(s, 14.5);
  EXPECT_EQ(tt.trial, 1);
  EXPECT_NEAR(tt.t_local, 1.5, 1e-12);
  EXPECT_EQ(active_intent(s, 14.5), &s.intents[0]);  // second trial
  EXPECT_EQ(active_intent(s, 23.5), nullptr);        // past the end
  EXPECT_EQ(trial_time(s, 23.5).trial, 2);

  EXPECT_EQ(intended_axis(s, 2.0), 2);
  EXPECT_EQ(intended_axis(s, 4.0), 5);  // dominant entry of [1, 0, 0, 0, 0, 6]
  EXPECT_EQ(intended_axis(s, 6.5), -1);  // release
  EXPECT_EQ(intended_axis(s, 0.1), -1);
  EXPECT_EQ(intended_direction(s, 4.0)[0], -1.0);  // sign of value
  EXPECT_EQ(intended_direction(s, 2.0), Vec6::Unit(2));
}

TEST(Scenario, EnvelopeIsSmoothAndBounded) {
  const Scenario s = parse_scenario(kBase, "omni.yaml");
  const Intent& in = s.intents[0];  // 1..3 s, ramp 0.5 s
  EXPECT_EQ(intent_envelope(in, 0.9), 0.0);
  EXPECT_NEAR(intent_envelope(in, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(intent_envelope(in, 1.25), 0.5, 1e-12);
  EXPECT_EQ(intent_envelope(in, 2.0), 1.0);
  EXPECT_NEAR(intent_envelope(in, 2.75), 0.5, 1e-12);
  double prev = 0.0;
  for (double t = 1.0; t < 1.5; t += 1e-3) {
    const double e = intent_envelope(in, t);
    EXPECT_GE(e, prev);
    EXPECT_LE(e - prev, 0.01);  // no jump
    prev = e;
  }
}

TEST(Scenario, MultisineStaysWithinAmplitude) {
  const Scenario s = parse_scenario(R"(
name: ident
duration_s: 20
intents:
  - kind: multisine
    start_s: 0
    end_s: 20
    ramp_s: 1
    amplitudes: [3, 3, 3, 0.2, 0.2, 0]
    frequencies_hz: [[0.1, 0.5, 1.3], [0.2], [0.3, 0.7], [0.4], [0.6, 1.1], []]
)",
                                    "ident.yaml");
  const Intent& in = s.intents[0];
  double peak0 = 0.0, energy1 = 0.0;
  for (double t = 0.0; t < 20.0; t += 1e-3) {
    const Vec6 v = multisine_value(in, t);
    EXPECT_LE(std::abs(v[0]), 3.0 + 1e-12);
    EXPECT_LE(std::abs(v[3]), 0.2 + 1e-12);
    EXPECT_EQ(v[5], 0.0);
    peak0 = std::max(peak0, std::abs(v[0]));
    energy1 += v[1] * v[1] * 1e-3;
  }
  EXPECT_GT(peak0, 1.0);     // it does excite
  EXPECT_GT(energy1, 20.0);  // ~ A^2/2 * T for a single sine = 90, minus ramps
  EXPECT_EQ(error_of(R"(
name: ident
duration_s: 20
intents:
  - {kind: multisine, start_s: 0, end_s: 20, amplitudes: [3, 0, 0, 0, 0, 0],
     frequencies_hz: [[], [], [], [], [], []]}
)"),
            "omni.yaml: 'intents[0].frequencies_hz[0]' = [] must not be empty when 'intents[0].amplitudes' "
            "entry 0 > 0");
  EXPECT_EQ(error_of(R"(
name: ident
duration_s: 20
intents:
  - {kind: multisine, start_s: 0, end_s: 20, amplitudes: [3, 0, 0, 0, 0, 0],
     frequencies_hz: [[80], [], [], [], [], []]}
)"),
            "omni.yaml: 'intents[0].frequencies_hz[0][0]' = 80 must be in (0, 50] Hz");
}

std::string scenario_path(const std::string& file) {
  const char* root = std::getenv("TELEOP_SOURCE_DIR");
  return std::string(root != nullptr ? root : TELEOP_SOURCE_DIR_FALLBACK) + "/deploy/scenarios/" +
         file;
}

// Every scenario in the tree (the shipped ones and those the suites run) loads strictly.
TEST(ShippedScenarios, EveryScenarioInTheTreeLoads) {
  for (const char* file : {"omnidirectional.yaml", "diagonal.yaml", "identification.yaml", "push_and_slide.yaml",
                           "../../tests/arming/scenarios/deflect_at_arming.yaml",
                           "../../tests/fault/scenarios/push_early.yaml",
                           "../../tests/integration/scenarios/push_short.yaml",
                           "../../tests/mujoco/scenarios/push_slide.yaml"}) {
    SCOPED_TRACE(file);
    EXPECT_NO_THROW(load_scenario(scenario_path(file)));
  }
}

TEST(ShippedScenarios, OmnidirectionalCoversEveryAxisBothWays) {
  const Scenario s = load_scenario(scenario_path("omnidirectional.yaml"));
  EXPECT_EQ(s.trials, 5);
  EXPECT_GT(s.rest_s, 0.0);
  int positive[6] = {0}, negative[6] = {0};
  for (const Intent& in : s.intents) {
    if (in.kind != IntentKind::kHoldDisplacement) continue;
    ASSERT_GE(in.axis, 0);
    (in.value > 0 ? positive : negative)[in.axis]++;
  }
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(positive[a], 1) << a;
    EXPECT_EQ(negative[a], 1) << a;
  }
}

TEST(ShippedScenarios, PushAndSlideHasAWallInItsWorld) {
  const Scenario s = load_scenario(scenario_path("push_and_slide.yaml"));
  const World w = load_world(scenario_path("../worlds/whiteboard.yaml"));
  ASSERT_TRUE(w.wall.has_value());
  // The tool starts in free space, in front of the wall along x_S.
  const Vec3 tip = w.start.X_WS.p + w.start.X_WS.R * w.tool.r_ST_S;
  EXPECT_GT(w.wall->normal_W.dot(tip - w.wall->point_W), 0.05);
  bool slides_up = false, slides_down = false, pushes = false;
  for (const Intent& in : s.intents) {
    if (in.kind != IntentKind::kPush) continue;
    pushes = pushes || in.target()[0] > 0;
    slides_up = slides_up || (in.target()[0] > 0 && in.target()[2] > 0);
    slides_down = slides_down || (in.target()[0] > 0 && in.target()[2] < 0);
  }
  EXPECT_TRUE(pushes && slides_up && slides_down);
}

TEST(ShippedScenarios, IdentificationExcitesAllAxes) {
  const Scenario s = load_scenario(scenario_path("identification.yaml"));
  ASSERT_EQ(s.intents.size(), 1u);
  EXPECT_EQ(s.intents[0].kind, IntentKind::kMultisine);
  EXPECT_GE(s.intents[0].end_s - s.intents[0].start_s, 55.0);
  EXPECT_TRUE((s.intents[0].amplitudes.array() > 0).all());
}

TEST(ShippedScenarios, DiagonalHasMultiAxisIntents) {
  const Scenario s = load_scenario(scenario_path("diagonal.yaml"));
  int multi = 0;
  for (const Intent& in : s.intents) {
    if ((in.direction.array() != 0).count() >= 2) ++multi;
  }
  EXPECT_GE(multi, 2);
}

}  // namespace
}  // namespace teleop::sim
