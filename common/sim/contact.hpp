#pragma once
// Contact world of the simulated vehicle: one flat wall touched by the tip of a rigid rod
// (the tool). Penalty normal force, regularised Coulomb plus viscous friction along the wall,
// and the transport of the tip force to the vehicle CoM (paper eq. 12). Used by the OMAV
// simulation, by the F/T sensor model and by tests of the interaction feedback.

#include "math/lie.hpp"

namespace teleop::sim {

using math::Vec3;
using math::Vec6;
using math::Wrench;

struct OmavState;

struct WallParams {
  Vec3 normal_W = -Vec3::UnitX();  // unit, in W, points out of the wall towards free space
  Vec3 point_W = Vec3(1.0, 0, 0);  // any point on the wall surface, in W [m]
  double stiffness_N_per_m = 2000.0;  // penalty stiffness along the normal [N/m]
  double damping_Ns_per_m = 30.0;     // penalty damping along the normal [N s/m]
  double mu_coulomb = 0.4;            // Coulomb friction coefficient [-]
  double viscous_Ns_per_m = 5.0;      // viscous friction along the wall [N s/m]
  // Slip speed over which Coulomb friction builds up (tanh regularisation) [m/s]. Keeps the
  // force continuous so a 1 kHz fixed-step integration does not chatter at stick.
  double slip_speed_eps_mps = 0.01;
};

struct ToolParams {
  Vec3 r_ST_S = Vec3(0.6, 0, 0);   // tool tip relative to the CoM, in S [m] (paper: ~0.6 m)
  Vec3 r_SF_S = Vec3(0.15, 0, 0);  // F/T sensor origin (between vehicle and rod), in S [m]
};

struct ContactResult {
  bool in_contact = false;
  Vec3 f_tip_W = Vec3::Zero();            // force of the wall on the tip, in W [N]
  Wrench wrench_ext_S = Wrench::Zero();      // the same force at the CoM, in S [N; N m] (eq. 12)
  double penetration_m = 0.0;             // depth of the tip behind the surface, >= 0 [m]
  Vec3 p_tip_W = Vec3::Zero();            // tip position in W [m]
  Vec3 v_tip_W = Vec3::Zero();            // tip velocity in W [m/s]
};

// The wall never pulls: the normal force is max(0, k d - c v_n). Friction opposes the
// tangential slip velocity of the tip. The rod is massless and rigid.
ContactResult contact(const WallParams& wall, const ToolParams& tool, const OmavState& state);

// Eq. (12) transport of a force acting at r_S (in S) to the CoM: [f; r x f].
inline Wrench wrench_at_com(const Vec3& f_S, const Vec3& r_S) {
  Wrench w;
  w << f_S, r_S.cross(f_S);
  return w;
}

}  // namespace teleop::sim
