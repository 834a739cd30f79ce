#pragma once
// The MuJoCo vehicle as a stability-suite plant (stability::Plant): the shipped overlay
// (deploy/config/vehicle_mujoco.yaml, every realism part on) with the suite's wall as its
// structure (a plane at x_W = 0.7 m, mu 0.3; the analytic wall's 5 N s/m viscous friction has
// no MuJoCo term), the start 2 mm short of it as in the suite's world, and the point's wall
// stiffness as the tip's (the soft ball is the contact's compliance).

#include "stability_suite.hpp"

namespace teleop::stability {

Plant mujoco_plant();

}  // namespace teleop::stability
