// Layering probe (tests/style/CMakeLists.txt): a header of the vehicle layer. Built against
// teleop::vehicle it compiles; against teleop::math alone (a layer below) it must not be found.
#include "vehicle/vehicle_core.hpp"

int teleop_layering_probe() { return static_cast<int>(teleop::vehicle::VehicleCore().mode()); }
