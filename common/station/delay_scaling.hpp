#pragma once
// Delay-scaled rate control: at a large round trip the station slows the rate-control
// command (eq. 8-9) in proportion to the delay, so the contact loop keeps the phase margin it
// has at `reference_rtt_s`:
//
//   scale = clamp(reference_rtt_s / rtt_est, min_scale, 1),   xi_cmd <- scale * xi_cmd
//
// Why: under rate control in contact the loop handle -> rate -> reference -> contact force
// -> (delay T) -> rendered force -> handle has an integrator; its crossover is about
// v_max K_v / K_rec, so the delay's phase at crossover grows with T. Scaling the gain by
// reference_rtt_s / T holds crossover x T, i.e. the phase margin, constant; and the motion the
// operator commands "blind" during one round trip (what makes the first-contact overshoot)
// stays what it is at reference_rtt_s. The steady state is the paper's: the handle returns to
// idle and the push equals the contact force felt (the scale multiplies a zero command).
// Below reference_rtt_s the scale is 1: the paper's method, unchanged.
//
// The round-trip estimate rises at once to a longer measured round trip and falls with time
// constant decay_s to a shorter one (a delay that grows is acted on now, one that shrinks is
// trusted slowly). The age of the newest Feedback is a lower bound on the delay too, so the
// command slows while feedback is missing. Until a round trip is measured the delay is
// unknown and the scale is min_scale. A measured round trip that is not finite, negative or
// above max_rtt_s is an outlier: rejected and counted, the estimate kept.

#include <cstdint>

namespace teleop::station {

struct DelayScalingParams {
  bool enabled = false;           // code default: the paper's method
  double reference_rtt_s = 0.4;   // [s] round trip up to which the command is not scaled (> 0)
  double min_scale = 0.05;        // [-] floor of the scale, (0, 1]
  double decay_s = 5.0;           // [s] time constant of the estimate's fall (> 0)
  double max_rtt_s = 30.0;        // [s] a longer measured round trip is an outlier (> reference_rtt_s)
};

struct DelayScalingState {
  bool has_estimate = false;
  double rtt_est_s = 0.0;        // [s] current round-trip estimate
  double scale = 1.0;            // [-] applied this step
  std::uint64_t rejected = 0;    // outlier round trips
};

// Updates `s` from this step's round trip (`measured`: the newest Feedback echoes a reference,
// `rtt_s` its round trip) and the age of the newest Feedback (`feedback_age_s`, < 0: none yet);
// returns the scale. Pure, no heap.
double delay_scale_step(const DelayScalingParams& p, DelayScalingState& s, bool measured,
                        double rtt_s, double feedback_age_s, double dt);

}  // namespace teleop::station
