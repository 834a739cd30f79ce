// Scale and overload acceptance (docs/cost.md), real services over real Cyclone DDS.
//
// FourPairs: four pairs (vehicle ids 1..4, 8 processes) on one domain: every pair reaches
// contact, nothing is rejected, nothing of another pair ever arrives (wrong_vehicle), one
// writer session per stream.
//
// Overload: one pair in contact while a SCHED_FIFO 90 spinner takes both cores for 2 s
// (the services run SCHED_OTHER; RT throttling leaves them 5 % of each second). The vehicle
// keeps tracking or holds by its watchdog only, the references it accepted arrive in order,
// none late (none waited more than vehicle.reference_timeout_s longer than the fastest of the
// 7 s before it: safety::LateFilter), and they move no faster than the station's rate limit
// allows (no jump); the pair tracks again after the hog.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "pairs.hpp"

namespace teleop::scale {
namespace {


TEST(FourPairs, OneCycloneDomainContactNoRejectsNoCrossTalk) {
  const integration::TestDir dir("scale-four-pairs");
  PairsOptions o;
  o.pairs = 4;
  o.domain = 225;
  o.dir = dir;
  const PairsRun run = run_pairs(o);
  std::printf("%s", pair_table(run).c_str());
  ASSERT_EQ(run.pairs.size(), 4u);
  for (const auto& r : run.pairs) {
    SCOPED_TRACE("pair " + std::to_string(r.id) + ": " + r.station_out + ", " + r.vehicle_out);
    ASSERT_EQ(r.station_rc, 0);
    ASSERT_EQ(r.vehicle_rc, 0);
    EXPECT_TRUE(r.contact()) << r.station.max_contact_force_N << " / " << r.vehicle.max_contact_force_N << " N";
    EXPECT_EQ(r.rejects(), 0u);
    EXPECT_EQ(r.cross_talk(), 0u);
    EXPECT_EQ(r.writer_sessions(), 3u) << "one writer per stream, never handed over";
    EXPECT_GE(r.station.arms, 1u);
  }
}

TEST(Overload, OnePairHoldsOrTracksUnderAHogAndRearms) {
  const integration::TestDir dir("scale-overload");
  PairsOptions o;
  o.pairs = 1;
  o.domain = 226;
  o.dir = dir;
  o.window_from_s = 1;
  o.window_s = 5;
  o.hog_at_s = 9;  // push_short pushes 6 N from 6 s to 17 s: in contact
  o.hog_s = 2;
  PairsRun run;
  try {
    run = run_pairs(o);
  } catch (const std::runtime_error& e) {
    if (std::string(e.what()).find("SCHED_FIFO") != std::string::npos) GTEST_SKIP() << e.what();
    throw;
  }
  std::printf("%s", pair_table(run).c_str());
  ASSERT_EQ(run.pairs.size(), 1u);
  const PairResult& r = run.pairs[0];
  ASSERT_EQ(r.station_rc, 0) << r.station_out;
  ASSERT_EQ(r.vehicle_rc, 0) << r.vehicle_out;
  EXPECT_GT(run.hog_cpu_s, 1.5) << "the hog did not get the CPUs";
  EXPECT_EQ(r.rejects(), 0u);  // late ones are the hog's backlog, refused: counted apart

  const OverloadReport rep = overload_report(r, run);
  EXPECT_EQ(rep.track.unexplained_holds, 0) << "the vehicle left track without its watchdog or a hold reference";
  EXPECT_TRUE(rep.in_order) << "a reference was applied out of order";
  // The station's v_ref_limit (1 m/s per axis, station.yaml) bounds the speed between
  // consecutive accepted references of one anchor: a jump would be faster.
  EXPECT_LE(rep.max_reference_speed_mps, 1.0 + 1e-6) << "reference jump";
  EXPECT_LE(rep.max_excess_delay_ms, 100.0) << "a reference was applied late (vehicle.reference_timeout_s 0.1 s, vehicle.yaml)";
  ASSERT_GE(rep.tracking_after_ms, 0) << "never tracked again after the hog";
  EXPECT_LT(rep.tracking_after_ms, 3000.0);
  std::printf("[figures] overload: hog %.2f s CPU; %d watchdog holds, max reference gap %.1f ms, largest delivery age "
              "%.1f ms (%.1f ms over the fastest before it), %llu late refused, tracking %.0f ms after the hog\n",
              run.hog_cpu_s, rep.track.watchdog_holds, rep.track.max_reference_gap_ms, rep.max_age_ms, rep.max_excess_delay_ms,
              static_cast<unsigned long long>(r.late()), rep.tracking_after_ms);
}

}  // namespace
}  // namespace teleop::scale
