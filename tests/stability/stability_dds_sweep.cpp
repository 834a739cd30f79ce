// The stability grid over real DDS on the analytic plant (dds_sweep.hpp: arguments, output).
// Exit code 1 if a point is not stable over DDS, 2 on a bad argument.

#include <cstdio>
#include <exception>

#include "dds_sweep.hpp"

int main(int argc, char** argv) {
  try {
    return teleop::stability::run_dds_sweep({argv + 1, argv + argc}, teleop::stability::Plant{});
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stability_dds_sweep: %s\n", e.what());
    return 2;
  }
}
