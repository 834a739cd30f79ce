// StationCore::step and VehicleCore::step must not touch the heap (STYLE #6): they run in
// the 1 kHz thread. Each is exercised through its branches under the allocation guard, and
// both together over a delayed two-way link with passivity, decoupling and delay scaling on.

#include "station/station_core.hpp"
#include "testing/alloc_guard.hpp"
#include "vehicle/pose_estimator.hpp"
#include "vehicle/tiltrotor_allocation.hpp"
#include "vehicle/vehicle_core.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

namespace teleop {
namespace {

TEST(AllocationGuard, CountsAllocations) {
  testing::AllocationGuard guard;
  std::vector<int>* v = new std::vector<int>(100);
  EXPECT_GE(guard.count(), 2u);
  delete v;
}

TEST(NoAllocation, StationCoreStep) {
  station::StationCore core;
  msgs::VehicleState vs;
  msgs::Feedback fb;
  fb.wrench_ext_S = {-5, 0, 1, 0, 0.3, 0};
  fb.echo_sequence = 1;
  station::StationInput in;
  in.feedback = &fb;
  in.X_MH.p = math::Vec3(0.05, -0.02, 0.01);
  in.X_MH.R = math::exp_so3(math::Vec3(0.1, 0.0, -0.1));
  testing::AllocationGuard guard;
  for (int i = 0; i < 2000; ++i) {
    in.t = 0.001 * i;
    in.vehicle_state = i > 10 ? &vs : nullptr;
    in.command = i == 5 ? station::OperatorCommand::kArm
                        : (i == 1500 ? station::OperatorCommand::kDisarm
                                     : station::OperatorCommand::kNone);
    in.feedback_received_t = i < 1000 ? in.t : 1.0;  // then stale: watchdog ramp branches
    vs.mode = i > 100 && i < 800 ? msgs::Mode::kTrack : msgs::Mode::kHold;
    vs.anchor_id = 1;
    core.step(in);
  }
  EXPECT_EQ(guard.count(), 0u);
}

TEST(NoAllocation, VehicleCoreStep) {
  vehicle::VehicleCore core;
  msgs::Reference ref;
  ref.mode = msgs::Mode::kTrack;
  ref.anchor_id = 1;
  ref.v_ref_Sref = {0.1, 0, 0};
  vehicle::VehicleInput in;
  in.wrench_ext_S << -3, 0, 0, 0, 0.2, 0;
  testing::AllocationGuard guard;
  for (int i = 0; i < 2000; ++i) {
    in.t = 0.001 * i;
    in.reference = i > 3 ? &ref : nullptr;
    in.reference_received_t = i < 1000 ? in.t : 1.0;  // then the watchdog fires
    if (i == 1500) ref.anchor_id = 2;
    in.state.X_WS.p = math::Vec3(0.001 * i, 0, 0);
    core.step(in);
    core.note_reference_valid();
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(core.reference_timeouts(), 1u);
}

// Both cores closed over a 40 ms + 40 ms link (fixed rings, no heap), every aid on: both
// passivity controllers, the three decoupling aids, delay scaling with a reference round
// trip below the link's so the command is really scaled. Armed, pushing against a 5 N
// contact along x_S, under the guard from the first step.
TEST(NoAllocation, BothCoresWithPassivityDecouplingAndDelayScaling) {
  station::StationParams sp;
  sp.passivity.mode = passivity::Mode::kControl;
  sp.decoupling.adaptive.enabled = true;
  sp.decoupling.snap.enabled = true;
  sp.decoupling.lock.enabled = true;
  sp.delay_scaling.enabled = true;
  sp.delay_scaling.reference_rtt_s = 0.02;  // below the link's 0.08 s: the scale is < 1
  vehicle::VehicleParams vp;
  vp.passivity.mode = passivity::Mode::kControl;
  station::StationCore station(sp);
  vehicle::VehicleCore vehicle(vp);
  constexpr std::size_t kDelaySteps = 40;  // each way, at 1 ms per step
  std::array<msgs::Reference, kDelaySteps> to_vehicle{};
  std::array<msgs::Feedback, kDelaySteps> to_station{};
  std::array<msgs::VehicleState, kDelaySteps> state_to_station{};
  station::StationInput sin;
  vehicle::VehicleInput vin;
  vin.wrench_ext_S << -5, 0, 0, 0, 0.3, 0;
  vin.in_contact = true;
  double min_scale = 1.0;
  const vehicle::VehicleOutput* vo = nullptr;
  testing::AllocationGuard guard;
  for (std::size_t i = 0; i < 6000; ++i) {
    const std::size_t slot = i % kDelaySteps;  // what was sent kDelaySteps steps ago arrives now
    const bool arrived = i >= kDelaySteps;
    sin.t = vin.t = 0.001 * static_cast<double>(i);
    sin.feedback = arrived ? &to_station[slot] : nullptr;
    sin.vehicle_state = arrived ? &state_to_station[slot] : nullptr;
    sin.feedback_received_t = sin.t;
    sin.command = i == 100 ? station::OperatorCommand::kArm : station::OperatorCommand::kNone;
    sin.set_axis_lock = i == 3000;
    sin.axis_lock = station::AxisLock::kTranslationOnly;
    sin.X_MH.p = math::Vec3(0.04, 0.01 * ((i / 1000) % 2), 0.0);  // one axis dominant, then two
    const station::StationOutput& so = station.step(sin);
    min_scale = std::min(min_scale, so.delay.scale);
    vin.reference = arrived ? &to_vehicle[slot] : nullptr;
    vin.reference_received_t = vin.t;
    if (arrived) vehicle.note_reference_valid();
    vo = &vehicle.step(vin);
    vin.state.X_WS = vo->X_WSref;  // a vehicle that tracks perfectly, one step late
    vin.state.v_W = vo->v_ref_W;
    to_vehicle[slot] = so.reference;
    to_station[slot] = vo->feedback;
    state_to_station[slot] = vo->vehicle_state;
  }
  EXPECT_EQ(guard.count(), 0u);
  // The branches really ran: armed and tracking, scaled, both dampers on the energy books.
  EXPECT_TRUE(station.armed());
  EXPECT_EQ(vo->mode, msgs::Mode::kTrack);
  EXPECT_LT(min_scale, 0.5);
  const passivity::PortState& station_port = station.last_output().passivity_port;
  EXPECT_GT(station_port.energy_in_J + station_port.energy_out_J, 0.0);
  EXPECT_GT(vo->passivity_port.energy_in_J + vo->passivity_port.energy_out_J, 0.0);
}

// The MuJoCo backend's flight-controller parts, saturated and not, with pose corrections.
TEST(NoAllocation, TiltrotorAllocationAndPoseEstimator) {
  const vehicle::TiltrotorAllocation allocation(vehicle::omav_geometry());
  vehicle::PoseEstimator estimator;
  estimator.reset({});
  std::array<double, vehicle::kTiltArms> tilt{};
  testing::AllocationGuard guard;
  for (int i = 0; i < 2000; ++i) {
    math::Wrench u;
    u << (i % 2 ? 400.0 : 5.0), 1, -2, 0.1, 0.2, 0.3;
    const vehicle::TiltrotorCommand c = allocation.allocate(u, math::exp_so3<double>(math::Vec3(0.01 * i, 0, 0)), tilt);
    tilt = c.tilt_rad;
    estimator.propagate(0.001, math::Vec3(0.01, 0, 0), math::Vec3(0, 0, 9.81));
    if (i % 10 == 0) estimator.correct(math::SE3{}, 5);
  }
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace teleop
