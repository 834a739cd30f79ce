// The stability grid over real DDS on the MuJoCo vehicle (mujoco_plant.hpp; arguments and
// output: tests/stability/dds_sweep.hpp), beside the same points in lockstep on it.
// Exit code 1 if a point is not stable over DDS, 2 on a bad argument.

#include <cstdio>
#include <exception>

#include "dds_sweep.hpp"
#include "mujoco_plant.hpp"

int main(int argc, char** argv) {
  try {
    return teleop::stability::run_dds_sweep({argv + 1, argv + argc}, teleop::stability::mujoco_plant());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mujoco_stability_dds_sweep: %s\n", e.what());
    return 2;
  }
}
