#pragma once
// Test support for the station core's arming rule: the vehicle's side of a two-way link
// (its Feedback echoing one of our references, its VehicleState tracking our anchor).

#include "station/station_core.hpp"

namespace teleop::station::testing {

// The vehicle's Feedback echoing `sent`, which it had held for `held_s` [s].
inline msgs::Feedback echo_of(const msgs::Reference& sent, double held_s = 0.0) {
  msgs::Feedback fb;
  fb.echo_sequence = sent.header.sequence_number;
  fb.echo_stamp_ns = sent.header.stamp_ns;
  fb.echo_held_ns = static_cast<std::int64_t>(held_s * 1e9);
  return fb;
}

// An arm request at in.t, then, 1 ms later, the vehicle's echo of that request's hold
// reference: the station arms on the second step. `in` keeps pointing at the echo (a link
// that stays two-way); returns the arming step's output.
inline StationOutput arm_two_way(StationCore& core, StationInput& in, msgs::Feedback& fb) {
  in.command = OperatorCommand::kArm;
  const msgs::Reference request = core.step(in).reference;
  fb = echo_of(request);
  in.command = OperatorCommand::kNone;
  in.t += 0.001;
  in.feedback = &fb;
  in.feedback_received_t = in.t;
  return core.step(in);
}

// One step at `t` on a link that stays two-way: the echo of the last reference arrives now.
inline StationOutput step_two_way(StationCore& core, StationInput& in, msgs::Feedback& fb, double t) {
  in.t = t;
  fb = echo_of(core.last_output().reference);
  in.feedback = &fb;
  in.feedback_received_t = t;
  return core.step(in);
}

}  // namespace teleop::station::testing
