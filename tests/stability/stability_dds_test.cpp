// Stability points over real DDS (dds_point.hpp): the 25 kN/m wall with 10 % loss at 0, 1
// and 2 s round trip, with the deployed delay-scaled rate control, stable by the suite's
// criteria, as in lockstep.

#include <gtest/gtest.h>

#include <cstdio>

#include "dds_point.hpp"
#include "harness.hpp"

namespace teleop::stability {
namespace {

struct DdsCase {
  const char* name;
  double rtt_s;
  DdsPair pair;
};

class OverDds : public ::testing::TestWithParam<DdsCase> {};

TEST_P(OverDds, TwentyFiveKilonewtonWallWithLossIsStable) {
  const DdsCase& c = GetParam();
  const Point p{c.rtt_s, lossy(), method("scaled"), 25000.0};
  const integration::TestDir dir(std::string("stability-dds-") + c.name);
  const DdsPointRun run = run_point_over_dds(p, c.pair, dir);
  ASSERT_EQ(run.station_rc, 0) << run.station_output;
  ASSERT_EQ(run.vehicle_rc, 0) << run.vehicle_output;
  ASSERT_GT(run.trace.t.size(), 0u) << "the station never armed:\n" << run.station_output;
  const sim::Scenario scenario = sim::load_scenario(scenario_path());
  const double duration_s = sim::total_duration_s(scenario);
  // The recording covers the scenario at 1 kHz; a loop stall skips cycles, so not exactly.
  EXPECT_GT(run.trace.t.back(), duration_s - 0.5);
  // A run disturbed by a loop stall was run once more; this one is asserted whatever happened.
  const PointResult& r = run.result;
  const PointResult lockstep = run_point(scenario, p);
  std::printf("[figures] over DDS %s (%s station, %s vehicle): %s overshoot %.3f settle %.2f s crossings %d/%d "
              "late energy %.3f J f_late %.2f N rendered %.2f N | lockstep: %s overshoot %.3f settle %.2f s "
              "f_late %.2f N\n",
              c.name, c.pair.station_vendor.c_str(), c.pair.vehicle_vendor.c_str(), r.stable ? "stable" : r.why.c_str(),
              r.overshoot, r.settling_time_s, r.crossings_push, r.crossings_slide, r.late_energy_J, r.f_late_mean_N,
              r.f_rendered_late_mean_N, lockstep.stable ? "stable" : lockstep.why.c_str(), lockstep.overshoot,
              lockstep.settling_time_s, lockstep.f_late_mean_N);
  EXPECT_TRUE(r.stable) << r.why;
  EXPECT_LT(r.overshoot, 0.5);
  // Settled at the push (the suite's 10 % band) and the operator feels it (transparency).
  EXPECT_NEAR(r.f_late_mean_N, 10.0, 1.0);
  EXPECT_LT(r.transparency_error, 0.10);
}

INSTANTIATE_TEST_SUITE_P(Points, OverDds,
                         ::testing::Values(DdsCase{"rtt0", 0.0, {"fastdds", "fastdds", 200}},
                                           DdsCase{"rtt1000", 1.0, {"cyclonedds", "cyclonedds", 201}},
                                           DdsCase{"rtt2000", 2.0, {"cyclonedds", "fastdds", 202}}),
                         [](const ::testing::TestParamInfo<DdsCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace teleop::stability
