#pragma once
// The parameter list of the rendered impedance, eq. (3) (config/fields.hpp): the keys
// `vehicle.impedance.{M, D, K}` that the vehicle loads and teleop-identify writes.

#include "config/fields.hpp"
#include "control/impedance.hpp"

namespace teleop::control {

// Where the list sits in the vehicle's config.
inline constexpr const char* kImpedanceSection[] = {"vehicle", "impedance"};

template <class V>
void impedance_fields(V& v, ImpedanceParams& p) {
  namespace rule = config::rule;
  v("M", p.M_v, "kg; kg m^2", rule::positive(), "rendered inertia, diagonal [x y z linear; x y z angular] in S");
  v("D", p.D_v, "N s/m; N m s/rad", rule::positive(), "rendered damping, diagonal in S");
  v("K", p.K_v, "N/m; N m/rad", rule::positive(), "rendered stiffness, diagonal in S");
}

}  // namespace teleop::control
