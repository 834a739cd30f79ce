// Delay-scaled rate control (delay_scaling.hpp): the scale per round trip, the estimator's
// rise, decay and outlier rejection, and the station core applying it to the command.

#include "station/delay_scaling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "station/station_core.hpp"

namespace teleop::station {
namespace {

DelayScalingParams on() {
  DelayScalingParams p;
  p.enabled = true;
  p.reference_rtt_s = 0.5;
  p.min_scale = 0.05;
  p.decay_s = 5.0;
  p.max_rtt_s = 30.0;
  return p;
}

TEST(DelayScaling, ScaleOfOneMeasuredRoundTrip) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    double rtt_s;
    double scale;  // expected, from reference_rtt_s / rtt clamped to [min_scale, 1]
  } cases[] = {
      {0.0, 1.0}, {0.1, 1.0}, {0.5, 1.0},  // up to the reference round trip: the paper's gain
      {1.0, 0.5}, {2.0, 0.25},             // above: reference / rtt
      {20.0, 0.05},                        // floored at min_scale (0.5 / 20 = 0.025)
  };
  for (const Case& c : cases) {
    DelayScalingState s;
    EXPECT_DOUBLE_EQ(delay_scale_step(on(), s, true, c.rtt_s, 0.0, 0.001), c.scale) << c.rtt_s;
    EXPECT_EQ(s.rejected, 0u);
  }
  DelayScalingState s;
  EXPECT_EQ(delay_scale_step(on(), s, false, nan, -1.0, 0.001), 0.05) << "unknown delay: min_scale";
  DelayScalingParams off = on();
  off.enabled = false;
  EXPECT_EQ(delay_scale_step(off, s, true, 2.0, 0.0, 0.001), 1.0) << "disabled: the paper's gain";
}

TEST(DelayScaling, OutliersAreRejectedAndCountedTheEstimateKept) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  DelayScalingState s;
  delay_scale_step(on(), s, true, 1.0, 0.0, 0.001);
  for (const double bad : {nan, inf, -0.2, 31.0}) {
    EXPECT_DOUBLE_EQ(delay_scale_step(on(), s, true, bad, 0.0, 0.001), 0.5) << bad;
    EXPECT_DOUBLE_EQ(s.rtt_est_s, 1.0) << bad;
  }
  EXPECT_EQ(s.rejected, 4u);
  // Before any good one, an outlier leaves the delay unknown.
  DelayScalingState fresh;
  EXPECT_EQ(delay_scale_step(on(), fresh, true, nan, 0.0, 0.001), 0.05);
  EXPECT_FALSE(fresh.has_estimate);
  EXPECT_EQ(fresh.rejected, 1u);
}

TEST(DelayScaling, RisesAtOnceFallsWithItsTimeConstant) {
  DelayScalingState s;
  delay_scale_step(on(), s, true, 0.1, 0.0, 0.001);
  delay_scale_step(on(), s, true, 2.0, 0.0, 0.001);
  EXPECT_DOUBLE_EQ(s.rtt_est_s, 2.0);  // a longer round trip is acted on in the same step
  const double dt = 0.001;
  for (int i = 0; i < 5000; ++i) delay_scale_step(on(), s, true, 0.1, 0.0, dt);
  // 5 s = one time constant: 0.1 + 1.9 e^-1; the 1 ms steps give (1 - dt/decay)^5000 =
  // e^-1.0001, a relative difference of 1e-4 (tolerance 1e-3).
  EXPECT_NEAR(s.rtt_est_s, 0.1 + 1.9 * std::exp(-1.0), 1e-3);
}

TEST(DelayScaling, MissingFeedbackSlowsTheCommand) {
  DelayScalingState s;
  delay_scale_step(on(), s, true, 0.1, 0.0, 0.001);
  // The newest Feedback is 1 s old: the delay is at least that.
  EXPECT_DOUBLE_EQ(delay_scale_step(on(), s, false, 0.0, 1.0, 0.001), 0.5);
  EXPECT_DOUBLE_EQ(s.rtt_est_s, 0.1);  // the age bounds the delay, it is not a measurement
}

// The core multiplies the rate command by the scale: the same handle offset commands a
// quarter of the velocity at a 2 s round trip as at 10 ms.
TEST(DelayScaling, StationCoreScalesTheCommand) {
  auto reference_speed = [](double rtt_s) {
    StationParams params;
    params.delay_scaling = on();
    params.rate.a_ref_limit_Sref.setZero();  // no slew limit: the command is reached in one step
    params.arm_ramp_s = 0.0;               // nor an arming ramp
    StationCore core(params);
    msgs::VehicleState vs;
    vs.q_WS = {1, 0, 0, 0};
    vs.q_WSref = {1, 0, 0, 0};
    msgs::Feedback fb;
    StationInput in;
    in.vehicle_state = &vs;
    in.feedback = &fb;
    in.command = OperatorCommand::kArm;
    in.X_MH.p = math::Vec3(0.1, 0.0, 0.0);
    in.t = 10.0;
    core.step(in);  // the arm request; its echo comes back one round trip later
    in.command = OperatorCommand::kNone;
    double v = 0.0;
    for (int i = 0; i < 3; ++i) {
      in.t = 10.0 + rtt_s + 0.001 * i;
      // The echo of a reference sent rtt_s before this feedback arrived, not held.
      fb.echo_sequence = 1;
      fb.echo_stamp_ns = static_cast<std::int64_t>(std::llround((in.t - rtt_s) * 1e9));
      in.feedback_received_t = in.t;
      v = core.step(in).reference.v_ref_Sref[0];
      vs.mode = msgs::Mode::kTrack;  // from the second step on the vehicle tracks our anchor
      vs.anchor_id = core.anchor_id();
    }
    return v;
  };
  EXPECT_NEAR(reference_speed(0.01), 0.1, 1e-12);  // v_max 1 /s x 0.1 m
  EXPECT_NEAR(reference_speed(2.0), 0.025, 1e-9);  // x 0.5 / 2
}

}  // namespace
}  // namespace teleop::station
