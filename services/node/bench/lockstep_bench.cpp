// Speed of the 1 kHz cores and of the lockstep host (both nodes, their ports, the links). Targets: each core step <= 5 us;
// lockstep >= 500x real time (the "x_real_time" counter: virtual seconds per wall second).

#include <benchmark/benchmark.h>

#include "lockstep_host.hpp"

namespace teleop {
namespace {

void BM_StationCoreStep(benchmark::State& state) {
  station::StationCore core;
  msgs::VehicleState vs;
  msgs::Feedback fb;
  fb.wrench_ext_S = {-8, 0.5, 2, 0, 1.2, 0};
  fb.echo_sequence = 1;
  station::StationInput in;
  in.vehicle_state = &vs;
  in.feedback = &fb;
  in.command = station::OperatorCommand::kArm;
  in.X_MH.p = math::Vec3(0.05, -0.01, 0.02);
  in.X_MH.R = math::exp_so3(math::Vec3(0.05, 0.1, -0.2));
  double t = 0.0;
  for (auto _ : state) {
    t += 0.001;
    in.t = t;
    in.feedback_received_t = t;
    benchmark::DoNotOptimize(core.step(in).tau_fb_M);
    in.command = station::OperatorCommand::kNone;
  }
}
BENCHMARK(BM_StationCoreStep);

void BM_VehicleCoreStep(benchmark::State& state) {
  vehicle::VehicleCore core;
  msgs::Reference ref;
  ref.mode = msgs::Mode::kTrack;
  ref.anchor_id = 1;
  ref.v_ref_Sref = {0.1, 0, 0.05};
  ref.w_ref_Sref = {0, 0.1, 0};
  vehicle::VehicleInput in;
  in.reference = &ref;
  in.state.X_WS.R = math::exp_so3(math::Vec3(0.01, 0.05, 0.3));
  in.state.v_W = math::Vec3(0.1, 0, 0);
  in.wrench_ext_S << -8, 0, 2, 0, 1.2, 0;
  double t = 0.0;
  for (auto _ : state) {
    t += 0.001;
    in.t = t;
    in.reference_received_t = t - 0.0005;
    benchmark::DoNotOptimize(core.step(in).u_S);
  }
}
BENCHMARK(BM_VehicleCoreStep);

// The deployed configs with a long push into a wall 0.1 m ahead of the tip (in contact after
// ~2 s), 10 ms each way, translation-only rate control so the push stays in contact.
service::LockstepOverrides long_push() {
  return {{{"bench.yaml", R"(
rate_control: {w_max: 0}
haptic:
  simulated:
    scenario:
      name: bench_push_slide
      duration_s: 100000
      intents:
        - {start_s: 1, end_s: 100000, kind: push, direction: [1, 0, 0.2, 0, 0, 0], value: 10, ramp_s: 0.5}
link: {impair: {reference: {enabled: true, delay_s: 0.01}}}
)"}},
          {{"bench.yaml", R"(
platform:
  simulated:
    world:
      name: bench_wall
      wall: {normal_W: [-1, 0, 0], point_W: [0.7, 0, 0], stiffness_N_per_m: 2000,
             damping_Ns_per_m: 30, mu_coulomb: 0.4, viscous_Ns_per_m: 5}
      tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}
      start: {p_W: [0, 0, 1.5]}
link: {impair: {feedback: {enabled: true, delay_s: 0.01}, vehicle_state: {enabled: true, delay_s: 0.01}}}
)"}}};
}

void BM_LockstepStepInContact(benchmark::State& state) {
  service::LockstepHost runner(long_push(), false);
  while (runner.time() < 5.0) runner.step();  // into steady contact
  if (!runner.last_sample().in_contact) {
    state.SkipWithError("lockstep bench: not in contact after 5 s");
    return;
  }
  std::int64_t in_contact = 0;
  for (auto _ : state) {
    runner.step();
    in_contact += runner.last_sample().in_contact ? 1 : 0;
  }
  state.counters["x_real_time"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * runner.dt(), benchmark::Counter::kIsRate);
  state.counters["contact_fraction"] =
      static_cast<double>(in_contact) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LockstepStepInContact);

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
