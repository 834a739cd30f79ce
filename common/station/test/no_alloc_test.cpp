// StationCore::step with every decoupling aid and the coupling meter on never touches the
// heap (the 1 kHz thread): arming on the echo and its ramp, locks switched, segments opened
// and closed, under the guard.

#include "station/station_core.hpp"
#include "testing/alloc_guard.hpp"

#include <gtest/gtest.h>

namespace teleop {
namespace {

TEST(NoAllocation, StationCoreStepWithDecoupling) {
  station::StationParams params;
  params.decoupling.adaptive.enabled = true;
  params.decoupling.snap.enabled = true;
  params.decoupling.lock.enabled = true;
  params.delay_scaling.enabled = true;
  station::StationCore core(params);
  msgs::VehicleState vs;
  msgs::Feedback fb;
  fb.wrench_ext_S = {-5, 0, 1, 0, 0.3, 0};
  station::StationInput in;
  in.feedback = &fb;
  in.vehicle_state = &vs;
  in.X_MH.R = math::exp_so3(math::Vec3(0.02, 0.0, -0.01));
  testing::AllocationGuard guard;
  for (int i = 0; i < 6000; ++i) {
    in.t = 0.001 * i;
    in.feedback_received_t = in.t;
    fb.echo_sequence = 1;  // a round trip of 0: delay scaling runs, at a scale of 1
    fb.echo_stamp_ns = 1000000LL * i;
    const double phase = (i % 2000) / 2000.0;  // hold, then rest: segments open and close
    in.X_MH.p = phase < 0.6 ? math::Vec3(0.05, 0.012, -0.004) : math::Vec3::Zero();
    in.command = i == 5 ? station::OperatorCommand::kArm
                        : (i == 5500 ? station::OperatorCommand::kDisarm
                                     : station::OperatorCommand::kNone);
    in.set_axis_lock = i == 2500 || i == 4200;
    in.axis_lock = i == 2500 ? station::AxisLock::kTranslationOnly : station::AxisLock::kFree;
    in.intended_axis = i < 3000 ? station::kUnknownIntent : (phase < 0.6 ? 0 : station::kNoIntent);
    core.step(in);
    if (core.armed()) {  // the vehicle tracks our anchor from the next cycle: the arming ramp runs
      vs.mode = msgs::Mode::kTrack;
      vs.anchor_id = core.anchor_id();
    }
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GE(core.coupling().summary().segments(), 2u);  // the branches really ran
}

}  // namespace
}  // namespace teleop
