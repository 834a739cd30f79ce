// Coupling metrics: per-segment ratios (all / same block / cross block), dominant-axis
// detection, time to speed, per-axis mean and std, online meter == offline segmentation.

#include "station/coupling_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace teleop::station {
namespace {

Vec6 u_of(double x, double y, double z, double r, double p, double w) {
  return (Vec6() << x, y, z, r, p, w).finished();
}

TEST(SegmentAccumulator, RatiosSplitByBlock) {
  SegmentAccumulator acc;
  acc.begin(0.0);
  acc.add(0.0, u_of(0.1, 0.03, 0.04, 0, 0, 0.05));
  const SegmentCoupling s = acc.finish(0, CouplingMeterParams{}.scale);
  EXPECT_EQ(s.axis, 0);
  EXPECT_NEAR(s.ratio_same, 0.5, 1e-12);   // ||(0.03, 0.04)|| / 0.1
  EXPECT_NEAR(s.ratio_cross, 0.5, 1e-12);  // 0.05 / 0.1
  EXPECT_NEAR(s.ratio_all, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(s.on_mean, 0.1, 1e-12);
  const SegmentCoupling yaw = acc.finish(5, CouplingMeterParams{}.scale);
  EXPECT_NEAR(yaw.ratio_same, 0.0, 1e-12);
  EXPECT_NEAR(yaw.ratio_cross, std::sqrt(0.01 + 0.0009 + 0.0016) / 0.05, 1e-12);
}

TEST(SegmentAccumulator, PureAxisIsZeroAndDominantAxisIsDetectedOnTheScale) {
  SegmentAccumulator acc;
  acc.begin(1.0);
  // 0.2 rad/s of roll is 0.67 of its scale, 0.02 m/s of x only 0.4 of its own.
  for (int k = 0; k < 100; ++k) acc.add(1.0 + 0.001 * k, u_of(0.02, 0, 0, 0.2, 0, 0));
  const SegmentCoupling s = acc.finish(kUnknownIntent, CouplingMeterParams{}.scale);
  EXPECT_EQ(s.axis, 3);
  EXPECT_NEAR(s.ratio_all, 0.1, 1e-12);
  SegmentAccumulator pure;
  pure.begin(0.0);
  for (int k = 0; k < 10; ++k) pure.add(0.001 * k, u_of(0, 0, -0.05, 0, 0, 0));
  EXPECT_EQ(pure.finish(kUnknownIntent, CouplingMeterParams{}.scale).axis, 2);
  EXPECT_EQ(pure.finish(2, CouplingMeterParams{}.scale).ratio_all, 0.0);
}

TEST(SegmentAccumulator, TimeToSpeedIsTheFirstCrossing) {
  SegmentAccumulator acc;
  acc.begin(2.0, 0.04);
  for (int k = 0; k <= 1000; ++k) {
    const double t = 2.0 + 0.001 * k;
    acc.add(t, u_of(0, -0.05 * std::min(1.0, (t - 2.0) / 0.5), 0, 0, 0, 0));  // ramp 0.5 s
  }
  const SegmentCoupling s = acc.finish(1, CouplingMeterParams{}.scale);
  EXPECT_NEAR(s.time_to_speed, 0.4, 1.5e-3);
  SegmentAccumulator never;
  never.begin(0.0, 1.0);
  never.add(0.0, u_of(0.5, 0, 0, 0, 0, 0));
  EXPECT_EQ(never.finish(0, CouplingMeterParams{}.scale).time_to_speed, -1.0);
}

TEST(CouplingSummary, MeanAndSampleStdPerAxis) {
  CouplingSummary sum;
  for (double r : {0.1, 0.2, 0.3}) {
    SegmentCoupling s;
    s.axis = 1;
    s.ratio_all = r;
    s.ratio_same = 2 * r;
    s.time_to_speed = r;
    sum.add(s);
  }
  SegmentCoupling none;  // no axis: ignored
  sum.add(none);
  const AxisCouplingStats& a = sum.axis(1);
  EXPECT_EQ(a.segments, 3u);
  EXPECT_NEAR(a.ratio_all_mean, 0.2, 1e-12);
  EXPECT_NEAR(a.ratio_all_std, 0.1, 1e-12);
  EXPECT_NEAR(a.ratio_same_mean, 0.4, 1e-12);
  EXPECT_EQ(a.timed_segments, 3u);
  EXPECT_NEAR(a.time_to_speed_std, 0.1, 1e-12);
  EXPECT_EQ(sum.axis(0).segments, 0u);
  EXPECT_EQ(sum.segments(), 3u);
  EXPECT_NEAR(sum.mean_ratio_all(), 0.2, 1e-12);
}

// Two holds (x then yaw) with rests between, each leaking a known amount.
std::vector<CouplingSample> two_holds(bool with_intent) {
  std::vector<CouplingSample> v;
  for (int k = 0; k < 6000; ++k) {
    CouplingSample s;
    s.t = 0.001 * k;
    int axis = kNoIntent;
    if (s.t >= 0.5 && s.t < 2.5) {
      axis = 0;
      s.u_S = u_of(0.05, 0.01, 0, 0, 0, 0);
    } else if (s.t >= 3.5 && s.t < 5.5) {
      axis = 5;
      s.u_S = u_of(0.006, 0.008, 0, 0, 0, 0.3);
    }
    s.intended_axis = with_intent ? axis : kUnknownIntent;
    v.push_back(s);
  }
  return v;
}

TEST(CouplingMeter, DetectsSegmentsOnlineLikeTheOfflineSplit) {
  for (bool with_intent : {true, false}) {
    const std::vector<CouplingSample> samples = two_holds(with_intent);
    CouplingMeter meter;
    for (const CouplingSample& s : samples) meter.update(s.t, s.u_S, s.intended_axis);
    meter.flush();
    const std::vector<SegmentCoupling> off = segment_coupling(samples);
    ASSERT_EQ(off.size(), 2u) << with_intent;
    EXPECT_EQ(off[0].axis, 0);
    EXPECT_EQ(off[1].axis, 5);
    EXPECT_NEAR(off[0].ratio_all, 0.2, 1e-9);
    EXPECT_NEAR(off[1].ratio_cross, 0.01 / 0.3, 1e-9);
    EXPECT_NEAR(off[0].t_start, 0.5, 1.5e-3);
    EXPECT_EQ(meter.summary().segments(), 2u);
    EXPECT_NEAR(meter.summary().axis(0).ratio_all_mean, off[0].ratio_all, 1e-12);
    EXPECT_NEAR(meter.summary().axis(5).ratio_all_mean, off[1].ratio_all, 1e-12);
    EXPECT_EQ(meter.last_segment().axis, 5);
  }
}

TEST(CouplingMeter, LiveRatioAndShortSegmentsDropped) {
  CouplingMeter meter;
  EXPECT_EQ(meter.live_ratio(), -1.0);
  for (int k = 0; k < 100; ++k) meter.update(0.001 * k, u_of(0, 0.05, 0.02, 0, 0, 0));
  EXPECT_TRUE(meter.in_segment());
  EXPECT_NEAR(meter.live_ratio(), 0.4, 1e-9);
  meter.update(0.1, Vec6::Zero());  // 0.1 s < min_segment_s: not counted
  EXPECT_FALSE(meter.in_segment());
  EXPECT_EQ(meter.summary().segments(), 0u);
}

}  // namespace
}  // namespace teleop::station
