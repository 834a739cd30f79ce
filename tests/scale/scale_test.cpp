// Scale and overload acceptance (docs/cost.md), real services over real Cyclone DDS.
//
// FourPairs: four pairs (vehicle ids 1..4, 8 processes) on one domain: every pair reaches
// contact, nothing is rejected, nothing of another pair ever arrives (wrong_vehicle), one
// writer session per stream.
//
// Overload: one pair in contact while a SCHED_FIFO 90 spinner takes both cores for 2 s
// (the services run SCHED_OTHER; RT throttling leaves them 5 % of each second). The vehicle
// keeps tracking or holds by its watchdog only, the references it accepted arrive in order
// and move no faster than the station's rate limit allows (no jump), and the pair tracks
// again after the hog.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "pairs.hpp"

namespace teleop::scale {
namespace {

using log::signals::ModeSignal;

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
  EXPECT_EQ(r.rejects(), 0u);

  integration::Recording vlog(r.vehicle_log);
  const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& received = vlog.channel<msgs::Reference>("teleop/v1/reference/received");
  vlog.read();
  const std::int64_t t0 = run.hog_from_ns - 1'000'000'000, t1 = run.hog_to_ns + 3'000'000'000;
  const auto report = integration::track_report(mode, received, t0, t1);
  EXPECT_EQ(report.unexplained_holds, 0) << "the vehicle left track without its watchdog or a hold reference";

  // In order, and no faster than the station's v_ref_limit (1 m/s per axis, station.yaml)
  // between consecutive accepted references of one anchor: a jump would be faster.
  double max_age_ms = 0, max_speed = 0;
  for (std::size_t i = 1; i < received.size(); ++i) {
    const msgs::Reference &a = received[i - 1].value, &b = received[i].value;
    ASSERT_GT(b.header.sequence_number, a.header.sequence_number) << "applied out of order at " << i;
    max_age_ms = std::max(max_age_ms, static_cast<double>(received[i].log_ns - b.header.stamp_ns) * 1e-6);
    if (a.mode != msgs::Mode::kTrack || b.mode != msgs::Mode::kTrack || a.anchor_id != b.anchor_id) continue;
    const double dt = static_cast<double>(b.header.stamp_ns - a.header.stamp_ns) * 1e-9;
    for (int k = 0; k < 3; ++k) max_speed = std::max(max_speed, std::abs(b.p_ref_W[k] - a.p_ref_W[k]) / dt);
  }
  EXPECT_LE(max_speed, 1.0 + 1e-6) << "reference jump";

  // Tracking again within 3 s of the hog's end.
  std::int64_t back = -1;
  for (const auto& m : mode)
    if (m.log_ns >= run.hog_to_ns && m.value.mode == 1) {
      back = m.log_ns;
      break;
    }
  ASSERT_GE(back, 0) << "never tracked again after the hog";
  EXPECT_LT(back - run.hog_to_ns, 3'000'000'000LL);
  std::printf("[figures] overload: hog %.2f s CPU; %d watchdog holds, %d commanded, max reference gap %.1f ms, "
              "largest delivery age %.1f ms, max reference speed %.3f m/s, tracking %.0f ms after the hog\n",
              run.hog_cpu_s, report.watchdog_holds, report.commanded_holds, report.max_reference_gap_ms, max_age_ms,
              max_speed, static_cast<double>(back - run.hog_to_ns) * 1e-6);
}

}  // namespace
}  // namespace teleop::scale
