#pragma once
// The parameter list of the rendered admittance, eq. (2) (config/fields.hpp): the keys
// `haptic.admittance.{M, D}` that the simulated haptic device loads and teleop-identify writes.

#include "config/fields.hpp"
#include "sim/haptic_arm.hpp"

namespace teleop::sim {

// Where the list sits in the station's config.
inline constexpr const char* kAdmittanceSection[] = {"haptic", "admittance"};

template <class V>
void fields(V& v, AdmittanceParams& p) {
  namespace rule = config::rule;
  v("M", p.M_adm, "kg; kg m^2", rule::positive(), "rendered inertia, diagonal [x y z linear; x y z angular] in H");
  v("D", p.D_adm, "N s/m; N m s/rad", rule::positive(), "rendered damping, diagonal in H");
}

}  // namespace teleop::sim
