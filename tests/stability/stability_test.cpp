// Stability suite assertions (lockstep, deterministic): with the paper's method the
// round-trip delay sweep finds a finite maximum stable delay on the stiff wall; the passivity
// stabilizer keeps push-and-slide stable (no sustained oscillation, overshoot < 50 %,
// settled, energy bounded) up to at least 500 ms with 10 % loss and with jitter, and the
// link's generated energy within the controller's reserve at 1 s; the deployed delay-scaled
// rate control keeps every point of a reduced grid (5-50 kN/m walls, 0-2 s, every link
// condition) stable and the rendered force within 10 % of the contact force up to 500 ms.

#include <gtest/gtest.h>

#include <cstdio>

#include "sim/scenario.hpp"
#include "stability_suite.hpp"

namespace teleop::stability {
namespace {

const sim::Scenario& scenario() {
  static const sim::Scenario s = sim::load_scenario(scenario_path());
  return s;
}

std::vector<PointResult> sweep(const LinkCondition& c, bool pc, double max_rtt, int points) {
  std::vector<PointResult> out;
  for (int k = 0; k < points; ++k) {
    out.push_back(run_point(scenario(), Point{max_rtt * k / (points - 1), c, pc ? method("tdpa") : method("paper")}));
    const PointResult& r = out.back();
    std::printf("  rtt %6.1f ms %-6s pc %-3s %-20s overshoot %.3f settle %.2f s x %d/%d "
                "minW %.3f J drift %.3f m\n",
                r.point.rtt_s * 1e3, c.name.c_str(), pc ? "on" : "off", r.stable ? "stable" : r.why.c_str(),
                r.overshoot, r.settling_time_s, r.crossings_push, r.crossings_slide,
                r.observed_min_J, r.max_drift_m);
  }
  return out;
}

TEST(Stability, WithoutStabilizerTheMaximumStableDelayIsFinite) {
  const std::vector<PointResult> off = sweep(clean(), false, 1.0, 31);
  const double max_rtt = max_stable_rtt(off);
  std::printf("maximum stable round trip without the stabilizer: %.1f ms\n", max_rtt * 1e3);
  EXPECT_GE(max_rtt, 0.1);  // a short delay is fine with the default gains ...
  EXPECT_LT(max_rtt, 1.0);  // ... but the sweep does find where it stops being stable
  EXPECT_FALSE(off.back().stable) << "1 s round trip should not be stable without it";
  // The observer sees the delay generate energy (W < 0), more the longer the delay.
  EXPECT_GT(off.front().observed_min_J, -0.05);
  EXPECT_LT(off[15].observed_min_J, -0.5);  // 500 ms
  EXPECT_LT(off.back().observed_min_J, off[15].observed_min_J);
}

TEST(Stability, WithStabilizerStableTo500msWithLossAndWithJitter) {
  const passivity::PassivityParams defaults;
  for (const LinkCondition& c : {lossy(), jittery()}) {
    const std::vector<PointResult> on = sweep(c, true, 0.5, 16);
    for (const PointResult& r : on) {
      EXPECT_TRUE(r.stable) << c.name << " at " << r.point.rtt_s * 1e3 << " ms: " << r.why;
      EXPECT_LT(r.overshoot, 0.5) << r.point.rtt_s;
      EXPECT_LE(r.crossings_push, 3) << r.point.rtt_s;
      EXPECT_LE(r.crossings_slide, 3) << r.point.rtt_s;
      // Bounded energy: what the link generated never exceeds the reserve.
      EXPECT_GE(r.observed_min_J, -defaults.energy_reserve_J - 1e-6) << r.point.rtt_s;
      EXPECT_NEAR(r.f_late_mean_N, 10.0, 1.0) << r.point.rtt_s;  // push = felt force, settled
    }
    EXPECT_GE(max_stable_rtt(on), 0.5);
  }
}

TEST(Stability, StabilizerBoundsTheGeneratedEnergyAndTheDriftAtOneSecond) {
  const passivity::PassivityParams defaults;
  const PointResult off = run_point(scenario(), Point{1.0, lossy(), method("paper")});
  const PointResult on = run_point(scenario(), Point{1.0, lossy(), method("tdpa")});
  std::printf("1 s, 10 %% loss: off minW %.3f J (%s), on minW %.3f J dissipated %.3f J "
              "drift max %.3f final %.3f m (%s)\n",
              off.observed_min_J, off.stable ? "stable" : off.why.c_str(), on.observed_min_J,
              on.dissipated_J, on.max_drift_m, on.final_drift_m,
              on.stable ? "stable" : on.why.c_str());
  EXPECT_LT(off.observed_min_J, -2.0 * defaults.energy_reserve_J);  // generated, unchecked
  EXPECT_GE(on.observed_min_J, -defaults.energy_reserve_J - 1e-6);
  EXPECT_GT(on.dissipated_J, 0.0);
  EXPECT_EQ(off.dissipated_J, 0.0);
  EXPECT_LT(on.late_energy_J, off.late_energy_J);  // the ringing is damped
  EXPECT_GT(on.max_drift_m, 0.0);
  EXPECT_LT(on.max_drift_m, 0.3);  // bounded: a fraction of the 0.1 m/s x 1 s it could be
}

TEST(Stability, DelayScaledRateControlIsStableToTwoSecondsOnEveryWall) {
  const Method scaled = method("scaled");
  const double t_ref = service::deployed_config("station", {})
                           .child("rate_control")
                           .child("delay_scaling")
                           .get<double>("reference_rtt_s", 0.0);
  ASSERT_GT(t_ref, 0.0);
  int points = 0;
  for (const double wall : {5000.0, 10000.0, 25000.0, 50000.0})
    for (const LinkCondition& c : {clean(), jittery(), lossy()})
      for (const double rtt : {0.0, 0.5, 1.0, 1.5, 2.0}) {
        const PointResult r = run_point(scenario(), Point{rtt, c, scaled, wall});
        ++points;
        EXPECT_TRUE(r.stable) << wall << " N/m " << c.name << " " << rtt << " s: " << r.why << " (overshoot "
                              << r.overshoot << ", settle " << r.settling_time_s << " s)";
        EXPECT_NEAR(r.f_late_mean_N, 10.0, 1.0) << wall << " " << c.name << " " << rtt;  // push = felt force
        // The scale is reference_rtt_s / rtt above the reference round trip; the in-band
        // round trip the station measures is the configured one plus up to a few 1 ms
        // cycles and the jitter (<= 20 ms), within 5 %.
        if (rtt > t_ref) {
          EXPECT_NEAR(r.min_delay_scale, t_ref / rtt, 0.05 * t_ref / rtt) << rtt;
        }
      }
  EXPECT_EQ(points, 60);
}

TEST(Stability, DelayScaledRateControlIsTransparentToHalfASecond) {
  for (const double rtt : {0.0, 0.25, 0.5}) {
    const PointResult r = run_point(scenario(), Point{rtt, lossy(), method("scaled"), 25000.0});
    std::printf("transparency at %.0f ms: rendered %.3f N, contact %.3f N, error %.4f\n", rtt * 1e3,
                r.f_rendered_late_mean_N, r.f_late_mean_N, r.transparency_error);
    EXPECT_LT(r.transparency_error, 0.10) << rtt;
    EXPECT_GT(r.f_rendered_late_mean_N, 9.0) << rtt;  // the operator does feel the push
  }
}

}  // namespace
}  // namespace teleop::stability
