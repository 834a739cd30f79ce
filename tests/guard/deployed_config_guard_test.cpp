// One source for every parameter: the stability and coupling suites run the deployed
// configs (deploy/config/*.yaml) plus overlays, and every key an overlay changes must be one
// the suite names (and prints). A suite that starts overriding anything else fails here.

#include <gtest/gtest.h>

#include "coupling_eval.hpp"
#include "lockstep_host.hpp"
#include "stability_suite.hpp"

namespace teleop {
namespace {

using Layers = std::vector<std::pair<std::string, std::string>>;

// The overridden keys ("key=value") that no named prefix covers.
std::vector<std::string> unnamed(const std::string& side, const Layers& layers, const std::vector<std::string>& named) {
  std::vector<std::string> out;
  for (const std::string& kv : service::overridden_keys(side, layers)) {
    bool covered = false;
    for (const auto& prefix : named) covered = covered || kv.rfind(prefix, 0) == 0;
    if (!covered) out.push_back(kv);
  }
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

template <class Named>
void expect_only_named(const service::LockstepOverrides& o, const Named& named, const char* suite) {
  const auto st = unnamed("station", o.station, named.station);
  const auto ve = unnamed("vehicle", o.vehicle, named.vehicle);
  EXPECT_TRUE(st.empty()) << suite << " overrides station keys it does not name: " << join(st);
  EXPECT_TRUE(ve.empty()) << suite << " overrides vehicle keys it does not name: " << join(ve);
  // And it does override something (the overlays reach the loaders).
  EXPECT_FALSE(service::overridden_keys("station", o.station).empty()) << suite;
  // The layers load strictly: an overlay key no loader reads would throw here.
  EXPECT_NO_THROW(service::LockstepHost(o, false)) << suite;
}

TEST(DeployedConfigGuard, StabilitySuiteChangesOnlyWhatItNames) {
  for (const stability::Method& m : stability::methods())
    for (const auto& c : {stability::clean(), stability::jittery(), stability::lossy()})
      expect_only_named(stability::point_overrides(stability::Point{0.4, c, m, 25000}), stability::named_overrides(),
                        "stability");
}

TEST(DeployedConfigGuard, CouplingSuiteChangesOnlyWhatItNames) {
  const sim::Scenario omni = coupling_eval::load("deploy/scenarios/omnidirectional.yaml");
  for (const auto m : coupling_eval::kAllMethods) {
    coupling_eval::RunOptions o;
    o.trials = 2;
    expect_only_named(coupling_eval::overrides(omni, m, o), coupling_eval::named_overrides(), "coupling");
  }
}

TEST(DeployedConfigGuard, AnUnnamedOverrideIsCaught) {
  // The guard itself: a suite that also softened the vehicle's stiffness would be reported.
  service::LockstepOverrides o = stability::point_overrides(stability::Point{0.4, stability::clean(), stability::Method{}});
  o.vehicle.push_back({"sneaky.yaml", "vehicle: {impedance: {K: [40, 40, 40, 4, 4, 4]}}\n"});
  const auto ve = unnamed("vehicle", o.vehicle, stability::named_overrides().vehicle);
  ASSERT_EQ(ve.size(), 1u) << join(ve);
  EXPECT_EQ(ve[0], "vehicle.impedance.K=[40, 40, 40, 4, 4, 4]");
}

}  // namespace
}  // namespace teleop
