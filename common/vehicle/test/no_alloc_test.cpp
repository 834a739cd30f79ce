// StationCore::step and VehicleCore::step must not touch the heap (STYLE #6): they run in
// the 1 kHz thread. Each is exercised through its branches under the allocation guard.

#include "alloc_guard.hpp"
#include "station/station_core.hpp"
#include "vehicle/pose_estimator.hpp"
#include "vehicle/tiltrotor_allocation.hpp"
#include "vehicle/vehicle_core.hpp"

#include <gtest/gtest.h>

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
