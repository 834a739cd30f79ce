// StationNode::cycle and VehicleNode::cycle -- each service's whole 1 kHz path but its
// transport: drain, device, core, device, offer, record -- never touch the heap on their
// thread (STYLE #6). Both nodes run in the lockstep host on the deployed configs with both
// passivity controllers, the three decoupling aids and delay scaling on, over a 50 ms + 50 ms
// link, both recording, while the vehicle pushes and slides on a wall; the allocation guard
// watches every step from the first arming to the end.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include <unistd.h>

#include "lockstep_host.hpp"
#include "testing/alloc_guard.hpp"

namespace teleop::service {
namespace {

// Wall 0.1 m ahead of the tool tip: a push along x_S, then a slide up while pushing.
const char* kPushSlide = R"(
haptic:
  simulated:
    scenario:
      name: no_alloc_push_slide
      duration_s: 8
      intents:
        - {start_s: 0.5, end_s: 5, kind: push, axis: 0, value: 10, ramp_s: 0.5}
        - {start_s: 5, end_s: 8, kind: push, direction: [1, 0, 1, 0, 0, 0], value: 10, ramp_s: 0.3}
)";
const char* kWall = R"(
platform:
  simulated:
    world:
      name: no_alloc_wall
      wall: {normal_W: [-1, 0, 0], point_W: [0.7, 0, 0], stiffness_N_per_m: 2000,
             damping_Ns_per_m: 30, mu_coulomb: 0.4, viscous_Ns_per_m: 5}
      tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}
      start: {p_W: [0, 0, 1.5], q_WS: [1, 0, 0, 0]}
)";
// Every aid on. Delay scaling's reference round trip is below the link's 0.1 s, so the
// command is really scaled.
const char* kStationAids = R"(
station: {passivity: {mode: control}}
rate_control: {delay_scaling: {enabled: true, reference_rtt_s: 0.05}}
decoupling: {adaptive: {enabled: true}, snap: {enabled: true}, lock: {enabled: true, initial: free}}
link: {impair: {reference: {enabled: true, delay_s: 0.05, seed: 1}}}
)";
const char* kVehicleAids = R"(
vehicle: {passivity: {mode: control}}
link: {impair: {feedback: {enabled: true, delay_s: 0.05, seed: 2}, vehicle_state: {enabled: true, delay_s: 0.05, seed: 3}}}
)";

TEST(NoAllocation, BothNodesCycleWithPassivityDecouplingAndDelayScaling) {
  const auto dir = std::filesystem::temp_directory_path() / ("node_no_alloc_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string station_log = "station: {log: " + (dir / "station.mcap").string() + "}\n";
  const std::string vehicle_log = "vehicle: {log: " + (dir / "vehicle.mcap").string() + "}\n";
  const LockstepOverrides o{{{"push.yaml", kPushSlide}, {"aids.yaml", kStationAids}, {"log.yaml", station_log}},
                            {{"wall.yaml", kWall}, {"aids.yaml", kVehicleAids}, {"log.yaml", vehicle_log}}};
  print_overrides(stdout, o);
  std::unique_ptr<LockstepHost> made;
  {
    const testing::AllocationGuard setup;
    made = std::make_unique<LockstepHost>(o, /*keep_trace=*/false);
    ASSERT_GT(setup.count(), 0u) << "the counting operator new is not in use";
  }
  LockstepHost& host = *made;
  // Until the first arming (the simulated operator arms at once; 5 s is the bound).
  while (host.last_sample().station_mode != msgs::Mode::kTrack && host.time() < 5.0) host.step();
  ASSERT_EQ(host.last_sample().station_mode, msgs::Mode::kTrack) << "the station never armed";
  const double t_armed = host.time();
  std::size_t allocations = 0;
  {
    const testing::AllocationGuard guard;
    while (host.time() < t_armed + 8.0) host.step();
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0u) << "over " << host.time() - t_armed << " s of cycles";

  // The branches really ran: tracking, in contact, scaled, both passivity controllers on.
  const StationSummary s = host.station_summary();
  const VehicleSummary v = host.vehicle_summary();
  EXPECT_EQ(host.last_sample().vehicle_mode, msgs::Mode::kTrack);
  EXPECT_GT(v.max_contact_force_N, 2.0);
  EXPECT_LT(s.delay_scaling.min_scale_armed, 0.9);
  EXPECT_TRUE(v.passivity_on);
  const LockstepSample& last = host.last_sample();
  EXPECT_GT(last.pass_station_in_J + last.pass_station_out_J, 0.0);
  EXPECT_GT(last.pass_vehicle_in_J + last.pass_vehicle_out_J, 0.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace teleop::service
