#pragma once
// The parameter lists of the simulated devices (config/fields.hpp): `haptic.simulated.*`,
// `haptic.admittance` and `platform.simulated.*`. The scenario and world keys, which take a
// file name or an inline mapping, are read beside these by the factories (their own lists:
// sim/scenario_fields.hpp, sim/world.hpp).

#include "config/fields.hpp"
#include "devices/simulated_haptic_device.hpp"
#include "devices/simulated_vehicle.hpp"
#include "sim/haptic_arm_fields.hpp"

namespace teleop::devices {

// A key of a simulated device that names a file or holds the mapping inline (the scenario,
// the world); the command line's file (`given`) wins over both. Empty `file` and not
// `is_inline`: nothing given.
struct FileOrInline {
  const char* name;  // "world"
  std::string key;   // "platform.simulated.world", for messages
  std::string file;
  bool is_inline = false;  // read it from own->child(name)
};

inline FileOrInline file_or_inline(const config::Map& device, const std::optional<config::Map>& own, const char* backend,
                                   const char* key, const std::optional<std::string>& given) {
  FileOrInline r{key, device.path(std::string(backend) + "." + key), given.value_or(""), false};
  if (!own) return r;
  if (own->is_mapping(key)) {
    if (given) own->ignore(key);  // the command line wins over the inline one
    else r.is_inline = true;
  } else if (const std::string from_file = own->get<std::string>(key, ""); !given) {
    r.file = from_file;
  }
  return r;
}

// The keys that name a file or hold the mapping inline.
inline constexpr const char* kScenarioKey = "scenario";
inline constexpr const char* kWorldKey = "world";

// `haptic.admittance`: what the device renders (eq. 2), whatever drives it.
template <class V>
void admittance_section(V& v, sim::AdmittanceParams& a) {
  v.section(sim::kAdmittanceSection[1], "eq. (2), rendered by the simulated arm; teleop-identify writes these keys",
            [&](auto& s) { sim::fields(s, a); });
}

std::vector<config::FieldDoc> simulated_haptic_keys(const std::string& prefix);
std::vector<config::FieldDoc> simulated_platform_keys(const std::string& prefix);

enum class OperatorModel { kPaperLike, kPerfect };

// `haptic.simulated` beside `scenario`; `trials` overrides the scenario's.
template <class V>
void simulated_haptic_fields(V& v, SimulatedHapticConfig& c, OperatorModel& model, int& trials) {
  namespace rule = config::rule;
  v.section("operator", "the simulated operator's model", [&](auto& o) {
    o.choice("model", model, {{"paper_like", OperatorModel::kPaperLike}, {"perfect", OperatorModel::kPerfect}},
             "paper_like: the paper's human arm; perfect: no tremor, no lag");
    o.apply([&] { c.human = model == OperatorModel::kPerfect ? sim::perfect_operator() : sim::paper_like_operator(); });
    o("seed", c.human.seed, "", rule::any(), "random seed of the operator's noise");
  });
  v("auto_arm", c.auto_arm, "", rule::any(), "press arm by itself while disarmed");
  v("linger_s", c.linger_s, "s", rule::non_negative(), "hands off after the script, before finished");
  v("trials", trials, "", rule::in(1, 100000), "repeat the script this often (overrides the scenario's)");
}

// `platform.simulated` beside `world`.
template <class V>
void simulated_platform_fields(V& v, SimulatedVehicleConfig& c) {
  namespace rule = config::rule;
  using sim::OmavParams;
  v.section("plant", "the simulated vehicle (gains: vehicle.impedance, vehicle.model)", [&](auto& p) {
    p.choice("model", c.omav.model, {{"ideal_impedance", OmavParams::kIdealImpedance}, {"rigid_body", OmavParams::kRigidBody}},
             "ideal_impedance: eq. (3) exactly; rigid_body: a rigid body under the impedance law");
    p("wrench_max", c.omav.wrench_max, "N; N m", rule::positive(), "actuator wrench saturation per axis of S");
  });
  v.section("ft_sensor", "the force/torque sensor at the tool", [&](auto& f) {
    f("noise_force_N", c.ft.noise_force_N, "N", rule::non_negative(), "noise std dev per sample and axis");
    f("noise_torque_Nm", c.ft.noise_torque_Nm, "N m", rule::non_negative(), "noise std dev per sample and axis");
    f("seed", c.ft.seed, "", rule::any(), "random seed of the noise");
  });
  v("contact_threshold_N", c.contact_threshold_N, "N", rule::positive(), "|f| at the CoM above which in_contact is reported");
}

}  // namespace teleop::devices
