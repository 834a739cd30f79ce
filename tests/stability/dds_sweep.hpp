#pragma once
// The stability grid over real DDS (dds_point.hpp) on a plant: every wall stiffness x round
// trip, 10 % loss, one pair of processes at a time (real time: ~23 s per point), the vendor
// pairing rotating over the four; one row per point beside the same point in lockstep on the
// same plant. A run disturbed by a loop stall (the station re-armed after a watchdog hold) is
// run once more and the second run counts ("(re-armed)" if that one was disturbed too).
// The command line of stability_dds_sweep and mujoco_stability_dds_sweep:
//
//   [--stiffness 5000,10000,25000,50000] [--rtts 0,0.5,1,1.5,2] [--method scaled]
//   [--dir /tmp/stability-dds-sweep]
//
// Returns the exit code: 1 if a point is not stable over DDS; throws std::invalid_argument
// naming a bad argument.

#include <string>
#include <vector>

#include "stability_suite.hpp"

namespace teleop::stability {

int run_dds_sweep(const std::vector<std::string>& args, const Plant& plant);

}  // namespace teleop::stability
