// The passivity observer/controller on single ports and on a delayed two-port: energies are
// booked by sign, kObserve never modifies, kControl keeps what leaves a port within what
// entered at the other one, the damper's correction is bounded, drift is integrated and
// returned, and no step allocates.

#include "passivity/tdpa.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <random>

#include "testing/alloc_guard.hpp"

namespace teleop::passivity {
namespace {

constexpr double kDt = 0.001;

Vec6 vec(double a, double b = 0, double c = 0, double d = 0, double e = 0, double f = 0) {
  Vec6 v;
  v << a, b, c, d, e, f;
  return v;
}

// Strict TDPA (no reserve) unless a test says otherwise.
PassivityParams with_mode(Mode m) {
  PassivityParams p;
  p.mode = m;
  p.energy_reserve_J = 0.0;
  return p;
}

TEST(Tdpa, OffPassesThroughAndBooksNothing) {
  PortState st;
  PortStep s;
  const Wrench F = vec(-5, 1, 0, 0, 0.2, 0);
  const Twist xi = vec(0.1, 0, 0, 0, 0, 0.1);
  EXPECT_EQ(force_port_step(with_mode(Mode::kOff), st, F, xi, 0.0, kDt, &s), F);
  EXPECT_EQ(flow_port_step(with_mode(Mode::kOff), st, xi, F, 0.0, kDt, &s), xi);
  EXPECT_EQ(st.energy_in_J, 0.0);
  EXPECT_EQ(st.energy_out_J, 0.0);
}

TEST(Tdpa, ObserveBooksPowerBySignAndModifiesNothing) {
  const PassivityParams p = with_mode(Mode::kObserve);
  PortState st;
  PortStep s;
  // Station: handle commands +x against a -x felt force: the operator feeds the link.
  const Wrench F = vec(-10);
  EXPECT_EQ(force_port_step(p, st, F, vec(0.2), 0.0, kDt, &s), F);
  EXPECT_DOUBLE_EQ(s.power_W, 2.0);
  EXPECT_DOUBLE_EQ(st.energy_in_J, 2.0 * kDt);
  // Commanding back along the force: the link pushes the operator, energy comes out.
  force_port_step(p, st, F, vec(-0.1), 0.0, kDt, &s);
  EXPECT_DOUBLE_EQ(s.power_W, -1.0);
  EXPECT_DOUBLE_EQ(st.energy_out_J, 1.0 * kDt);
  EXPECT_DOUBLE_EQ(s.observed_J, -1.0 * kDt);  // nothing reported by the vehicle yet
  EXPECT_EQ(s.damping, 0.0);
  // Vehicle: reference into the wall (+x) against the wall's -x force: energy out.
  PortState veh;
  EXPECT_EQ(flow_port_step(p, veh, vec(0.2), vec(-10), 0.0, kDt, &s), vec(0.2));
  EXPECT_DOUBLE_EQ(s.power_W, -2.0);
  EXPECT_DOUBLE_EQ(veh.energy_out_J, 2.0 * kDt);
}

TEST(Tdpa, ForcePortNeverLetsOutMoreThanReportedAndBoundsTheCorrection) {
  const PassivityParams p = with_mode(Mode::kControl);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  PortState st;
  double remote = 0.0;
  int active = 0;
  for (int k = 0; k < 20000; ++k) {
    remote += std::abs(n(rng)) * 2e-3;  // the vehicle reports a growing input
    Wrench F;
    Twist xi;
    for (int i = 0; i < 6; ++i) {
      F[i] = 10.0 * n(rng);
      xi[i] = 0.3 * n(rng);
    }
    PortStep s;
    const Wrench Fp = force_port_step(p, st, F, xi, remote, kDt, &s);
    ASSERT_LE(st.energy_out_J, remote + 1e-12) << "step " << k;
    ASSERT_GE(s.observed_J, -1e-12);
    ASSERT_GE(s.damping, 0.0);
    ASSERT_LE((Fp - F).norm(), F.norm() + 1e-9);
    if (s.damping > 0.0) {
      ++active;
      // Exactly the budget left this step: the damper never takes more than needed.
      ASSERT_NEAR(s.observed_J, 0.0, 1e-12);
    }
  }
  EXPECT_GT(active, 100);  // the budget was really binding
  EXPECT_GT(st.dissipated_J, 0.0);
}

TEST(Tdpa, FlowPortStopsMotionIntoTheWallWithoutBudget) {
  const PassivityParams p = with_mode(Mode::kControl);
  PortState st;
  PortStep s;
  // No energy from the station: the reference along the contact force's opposite is cancelled,
  // the tangential part (sliding along the wall) is kept.
  const Twist xi = flow_port_step(p, st, vec(0.2, 0, 0.1), vec(-10), 0.0, kDt, &s);
  EXPECT_NEAR(xi[0], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(xi[2], 0.1);
  EXPECT_NEAR(s.damping, 0.2 / 10.0, 1e-12);
  EXPECT_NEAR(st.energy_out_J, 0.0, 1e-15);
  // With enough budget it passes unchanged.
  const Twist xi2 = flow_port_step(p, st, vec(0.2, 0, 0.1), vec(-10), 1.0, kDt, &s);
  EXPECT_EQ(xi2, vec(0.2, 0, 0.1));
  EXPECT_EQ(s.damping, 0.0);
  // Moving away from the wall returns energy and never triggers the damper.
  flow_port_step(p, st, vec(-0.2), vec(-10), 0.0, kDt, &s);
  EXPECT_DOUBLE_EQ(s.power_W, 2.0);
}

TEST(Tdpa, UndelayedLinkIsLosslessAndDelayedOneIsObservedAndControlled) {
  // Station commands a rate, the vehicle pushes a spring with it, the force comes back: the
  // classic delayed two-port. Undelayed, the energy in at one port equals the energy out at
  // the other; with delay the observer sees a deficit that the controller removes.
  auto run = [](Mode mode, int delay_steps, double* min_w_station, double* min_w_vehicle,
                double* energy_gap) {
    const PassivityParams p = with_mode(mode);
    PortState st, veh;
    DriftState drift;
    std::deque<double> to_vehicle_energy(delay_steps + 1, 0.0), to_station_energy(delay_steps + 1, 0.0);
    std::deque<Twist> to_vehicle_xi(delay_steps + 1, Twist::Zero());
    std::deque<Wrench> to_station_f(delay_steps + 1, Wrench::Zero());
    double x_handle = 0.0, v_handle = 0.0, x_ref = 0.0;
    *min_w_station = 1e9;
    *min_w_vehicle = 1e9;
    for (int k = 0; k < 20000; ++k) {
      // Station: a handle mass on a spring, pushed by 10 N, rate command v = x_handle.
      const Twist xi_cmd = vec(x_handle);
      PortStep ss;
      const Wrench F = force_port_step(p, st, to_station_f.front(), xi_cmd, to_station_energy.front(), kDt, &ss);
      const double a = (10.0 + F[0] - 50.0 * x_handle - 5.0 * v_handle) / 10.0;
      v_handle += a * kDt;
      x_handle += v_handle * kDt;
      // Vehicle: a spring at the reference position (the undelayed loop is stable).
      const Wrench f = vec(-20.0 * std::max(0.0, x_ref));
      PortStep vs;
      const Twist xi = flow_port_step_with_drift(p, veh, drift, to_vehicle_xi.front(), f,
                                                 to_vehicle_energy.front(), kDt, &vs);
      x_ref += xi[0] * kDt;
      if (k > 0) {
        *min_w_station = std::min(*min_w_station, ss.observed_J);
        *min_w_vehicle = std::min(*min_w_vehicle, vs.observed_J);
      }
      to_vehicle_xi.pop_front();
      to_vehicle_xi.push_back(xi_cmd);
      to_station_f.pop_front();
      to_station_f.push_back(f);
      to_vehicle_energy.pop_front();
      to_vehicle_energy.push_back(st.energy_in_J);
      to_station_energy.pop_front();
      to_station_energy.push_back(veh.energy_in_J);
    }
    *energy_gap = (st.energy_in_J - st.energy_out_J) + (veh.energy_in_J - veh.energy_out_J);
  };
  double ws, wv, gap;
  run(Mode::kObserve, 0, &ws, &wv, &gap);
  // One step of transport each way: nearly lossless.
  EXPECT_GT(ws, -0.05);
  EXPECT_GT(wv, -0.05);
  double ws_d, wv_d, gap_d;
  run(Mode::kObserve, 300, &ws_d, &wv_d, &gap_d);  // 300 ms each way
  std::cout << "observed min W: undelayed " << std::min(ws, wv) << " J, delayed "
            << std::min(ws_d, wv_d) << " J\n";
  EXPECT_LT(std::min(ws_d, wv_d), -0.1);  // the delay generates energy the PO sees
  double ws_c, wv_c, gap_c;
  run(Mode::kControl, 300, &ws_c, &wv_c, &gap_c);
  EXPECT_GE(ws_c, -1e-9);
  EXPECT_GE(wv_c, -1e-9);
}

TEST(Tdpa, ReserveLetsThatMuchThroughAndNoMore) {
  PassivityParams p = with_mode(Mode::kControl);
  p.energy_reserve_J = 0.5;
  PortState st;
  PortStep s;
  double first_cut_J = -1.0;
  for (int k = 0; k < 100000; ++k) {
    flow_port_step(p, st, vec(0.2), vec(-10), 0.0, kDt, &s);  // 2 W out, nothing reported
    if (s.damping > 0.0 && first_cut_J < 0.0) first_cut_J = st.energy_out_J;
  }
  EXPECT_NEAR(first_cut_J, 0.5, 2.0 * kDt + 1e-12);  // unmodified until the reserve is spent
  EXPECT_NEAR(st.energy_out_J, 0.5, 1e-9);           // and never beyond it
}

TEST(Tdpa, DriftIsIntegratedAndReturnedInFreeSpace) {
  PassivityParams p = with_mode(Mode::kControl);
  PortState st;
  DriftState d;
  PortStep s;
  // No budget, pushing into the wall for 1 s: the reference is held back, drift grows.
  for (int k = 0; k < 1000; ++k) flow_port_step_with_drift(p, st, d, vec(0.1), vec(-5), 0.0, kDt, &s);
  EXPECT_NEAR(d.drift_S[0], -0.1, 2e-3);
  EXPECT_NEAR(d.max_drift_m, 0.1, 2e-3);
  // Still in contact, operator at rest: the drift is left alone (returning it would push).
  for (int k = 0; k < 1000; ++k) flow_port_step_with_drift(p, st, d, vec(0.0), vec(-5), 0.0, kDt, &s);
  EXPECT_NEAR(d.drift_S[0], -0.1, 2e-3);
  // Out of contact: the drift is returned at the configured rate, bounded speed.
  for (int k = 0; k < 20000; ++k) flow_port_step_with_drift(p, st, d, vec(0.0), vec(0.0), 0.0, kDt, &s);
  EXPECT_LT(std::abs(d.drift_S[0]), 1e-4);
  EXPECT_NEAR(d.max_drift_m, 0.1, 2e-3);
  // Observe mode never drifts.
  DriftState d2;
  PortState st2;
  flow_port_step_with_drift(with_mode(Mode::kObserve), st2, d2, vec(0.1), vec(-5), 0.0, kDt, &s);
  EXPECT_EQ(d2.drift_S, Vec6::Zero());
}

TEST(Tdpa, ConfigTextAndValidationNameTheKey) {
  EXPECT_EQ(mode_from_string("control"), Mode::kControl);
  EXPECT_EQ(to_string(Mode::kObserve), "observe");
  try {
    mode_from_string("on", "station.passivity.mode");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "'station.passivity.mode' = 'on' must be one of off, observe, control");
  }
  PassivityParams p;
  EXPECT_NO_THROW(validate(p));
  p.energy_reserve_J = -1.0;
  try {
    validate(p, "vehicle.passivity");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "vehicle.passivity.energy_reserve_J = -1 must be >= 0");
  }
}

TEST(Tdpa, StepsDoNotAllocate) {
  const PassivityParams p = with_mode(Mode::kControl);
  PortState st, veh;
  DriftState d;
  PortStep s;
  teleop::testing::AllocationGuard guard;
  for (int k = 0; k < 1000; ++k) {
    force_port_step(p, st, vec(-3, 1), vec(0.1, 0.2), 0.0, kDt, &s);
    flow_port_step_with_drift(p, veh, d, vec(0.1, 0.2), vec(-3, 1), 0.0, kDt, &s);
  }
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace teleop::passivity
