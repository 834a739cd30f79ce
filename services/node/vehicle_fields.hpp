#pragma once
// The vehicle's own parameter lists (config/fields.hpp); the shared sections are in
// common_fields.hpp. Each key is written here once.

#include "common_fields.hpp"
#include "control/impedance_fields.hpp"
#include "vehicle/vehicle_core.hpp"
#include "vehicle_config.hpp"

namespace teleop::service {

// The keys of the `vehicle` section beside the run keys.
template <class V>
void vehicle_fields(V& v, double& state_rate_hz, vehicle::VehicleParams& p) {
  v("state_rate_hz", state_rate_hz, "Hz", rule::positive(), "rate of the vehicle_state stream");
  v("reference_timeout_s", p.reference_timeout, "s", rule::positive(),
    "hold when the last valid reference is older (the vehicle's watchdog)");
  v("extrapolate_reference", p.extrapolate_reference, "", rule::any(), "extrapolate the reference between samples");
  auto& imp = p.impedance;
  v.section(control::kImpedanceSection[1], "eq. (3), rendered; teleop-identify writes these keys",
            [&](auto& m) { control::impedance_fields(m, imp); });
  v.section("control", "the impedance law's actuator limits", [&](auto& m) {
    m("force_limit", imp.force_limit_S, "N", rule::positive(), "saturation of u_S per axis of S");
    m("torque_limit", imp.torque_limit_S, "N m", rule::positive(), "saturation of u_S per axis of S");
    m("external_wrench_feedforward", imp.external_wrench_feedforward, "", rule::any(),
      "feed the measured contact wrench forward (false: plain PD, the plant's inertia shows)");
  });
  v.section("model", "the controller's plant model", [&](auto& m) {
    m("mass_kg", imp.mass, "kg", rule::positive(), "mass");
    m("inertia", config::Diagonal<3>{imp.J}, "kg m^2", rule::positive(), "inertia diagonal at the CoM in S");
  });
}

// Every vehicle key but `dds` and `platform` (the device registry's).
template <class V>
void fields(V& v, VehicleConfig& c) {
  common_fields(v, c.common, "vehicle", [&](auto& s) {
    vehicle_fields(s, c.state_rate_hz, c.core);
    passivity_section(s, c.core.passivity);
  });
  v.checked_section("validation", "received samples outside these are rejected and counted", [&](auto& s) {
    handover_fields(s, c.receive_timing, c.core.reference_timeout);
    s.section("reference", "motion limits of received references",
              [&](auto& f) { motion_limit_fields(f, c.reference_limits); });
  });
  link_section(v, c.link, {stream_name<msgs::Feedback>(), stream_name<msgs::VehicleState>()});
}

}  // namespace teleop::service
