// Cost of one 1 kHz tick of each simulated device, to check the simulation leaves the
// lockstep runner far faster than real time.
#include <benchmark/benchmark.h>

#include "sim/sim.hpp"

namespace teleop::sim {
namespace {

Scenario bench_scenario() {
  return parse_scenario(R"(
name: bench
duration_s: 1000
intents:
  - {start_s: 0, end_s: 1000, kind: hold_displacement, direction: [1, 1, 0, 0, 0, 5], value: 0.05, ramp_s: 1}
)",
                        "bench.yaml");
}

void BM_OperatorAndArm(benchmark::State& state) {
  SimulatedOperator op(paper_like_operator(), bench_scenario());
  HapticArm arm(AdmittanceParams{}, paper_like_operator());
  double t = 0.0;
  for (auto _ : state) {
    const Wrench act = op.active_wrench_H(t, arm.state());
    benchmark::DoNotOptimize(arm.step(1e-3, act, Wrench::Zero()));
    t += 1e-3;
  }
}
BENCHMARK(BM_OperatorAndArm);

void BM_OmavRigidBodyWithContactAndSensor(benchmark::State& state) {
  OmavParams p;
  p.model = OmavParams::kRigidBody;
  Omav omav(p, OmavState{});
  WallParams wall;
  wall.point_W = Vec3(0.58, 0, 0);
  ToolParams tool;
  FtSensor sensor(FtSensorParams{}, tool);
  Wrench u = Wrench::Zero();
  u[0] = 1.0;
  u[2] = 0.5;
  for (auto _ : state) {
    const ContactResult c = contact(wall, tool, omav.state());
    benchmark::DoNotOptimize(sensor.measure_at_com_S(c));
    omav.step(1e-3, u, c.wrench_ext_S, control::TrackingError{});
  }
}
BENCHMARK(BM_OmavRigidBodyWithContactAndSensor);

void BM_OmavIdealImpedance(benchmark::State& state) {
  Omav omav(OmavParams{}, OmavState{});
  const math::SE3 X_ref;
  Wrench f = Wrench::Zero();
  f[0] = 3.0;
  for (auto _ : state) {
    const control::TrackingError e =
        tracking_error(omav.state(), X_ref, Vec3::Zero(), Vec3::Zero());
    omav.step(1e-3, Wrench::Zero(), f, e);
    benchmark::DoNotOptimize(omav.state());
  }
}
BENCHMARK(BM_OmavIdealImpedance);

}  // namespace
}  // namespace teleop::sim

BENCHMARK_MAIN();
