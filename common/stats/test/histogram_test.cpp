// Property tests of the streaming histogram against the exact nearest-rank percentiles of
// the same samples (a sort), over the whole covered range: the answer is within the stated
// relative error (half a bin over its lower edge, 1 / 512) of the exact sample, at every
// quantile, for spreads from one cluster to nine decades.

#include "stats/histogram.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "testing/alloc_guard.hpp"

namespace teleop::stats {
namespace {

const double kQs[] = {0.0, 0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999, 1.0};

// Every quantile of `values` within the bound (relative, or kLowest absolute below it).
void expect_within_bound(std::vector<double> values, const char* what) {
  LogHistogram h;
  for (double v : values) h.add(v);
  std::sort(values.begin(), values.end());
  for (double q : kQs) {
    const double exact = nearest_rank(values, q);
    const double bound = exact < LogHistogram::kLowest ? LogHistogram::kLowest : LogHistogram::kRelativeError * exact;
    EXPECT_NEAR(h.percentile(q), exact, bound) << what << " q=" << q;
  }
  EXPECT_EQ(h.min(), values.front());
  EXPECT_EQ(h.max(), values.back());
  EXPECT_EQ(h.count(), values.size());
}

TEST(LogHistogram, EmptyAnswersZero) {
  LogHistogram h;
  EXPECT_EQ(h.percentile(0.5), 0.0);
  EXPECT_EQ(h.count(), 0u);
}

TEST(LogHistogram, MatchesASortWithinTheStatedRelativeError) {
  std::mt19937_64 rng(20261220);
  for (int trial = 0; trial < 20; ++trial) {
    // Log-uniform over 0.01 .. 1e8 (us: 10 ns .. 100 s), 1 .. 20000 samples.
    std::uniform_real_distribution<double> log10v(-2.0, 8.0);
    std::uniform_int_distribution<int> n(1, 20000);
    std::vector<double> v(static_cast<std::size_t>(n(rng)));
    for (double& x : v) x = std::pow(10.0, log10v(rng));
    expect_within_bound(v, "log-uniform");
  }
  for (double centre : {40.0, 1000.0, 2.0e6, 3.0e7}) {
    // One narrow cluster (a round trip with 0.1 % jitter): the case the old fixed bins failed.
    std::normal_distribution<double> d(centre, 1e-3 * centre);
    std::vector<double> v(5000);
    for (double& x : v) x = d(rng);
    expect_within_bound(v, "cluster");
  }
}

TEST(LogHistogram, ABinEdgeIsNeverAnsweredByTheNextBin) {
  // Samples exactly on octave and sub-bin edges, and just below them.
  std::vector<double> v;
  for (int e = LogHistogram::kMinExp; e < LogHistogram::kMaxExp; ++e)
    for (int s : {0, 1, 255}) {
      const double edge = std::ldexp(1.0 + s / 256.0, e);
      v.push_back(edge);
      v.push_back(std::nextafter(edge, 0.0));
    }
  expect_within_bound(v, "edges");
}

TEST(LogHistogram, BelowAndAboveTheRange) {
  LogHistogram h;
  h.add(-5.0);  // counts as 0
  h.add(0.01);
  h.add(2e8);
  h.add(3e8);
  EXPECT_EQ(h.count(), 4u);
  EXPECT_EQ(h.min(), 0.0);
  EXPECT_NEAR(h.percentile(0.25), 0.0, LogHistogram::kLowest);
  EXPECT_NEAR(h.percentile(0.5), 0.0, LogHistogram::kLowest);
  EXPECT_EQ(h.overflow(), 2u);
  EXPECT_EQ(h.percentile(1.0), 3e8);  // the overflow bin answers with the exact max
}

TEST(LogHistogram, ThirtySecondRoundTripsKeepTheirMedian) {
  // 30 s +- 10 ms of jitter in us: p50 must not collapse to the max.
  LogHistogram h;
  for (int i = 0; i < 1000; ++i) h.add(30.0e6 + 10.0 * (i - 500));
  EXPECT_NEAR(h.percentile(0.5), 30.0e6 - 10.0, LogHistogram::kRelativeError * 30.0e6);
  EXPECT_LT(h.percentile(0.5), h.max());
  EXPECT_EQ(h.overflow(), 0u);
}

TEST(LogHistogram, MergeEqualsAddingBoth) {
  LogHistogram a, b, both;
  for (int i = 1; i <= 1000; ++i) {
    (i % 3 ? a : b).add(i * 1.7);
    both.add(i * 1.7);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), both.count());
  for (double q : kQs) EXPECT_EQ(a.percentile(q), both.percentile(q));
  EXPECT_EQ(a.min(), both.min());
  EXPECT_EQ(a.max(), both.max());
}

TEST(LogHistogram, AddAndPercentileNeverAllocate) {
  LogHistogram h;
  double sink = 0;
  testing::AllocationGuard guard;
  for (int i = 0; i < 10000; ++i) h.add(i * 13.0);
  sink += h.percentile(0.99) + h.summary().p999;
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT(sink, 0.0);
}

TEST(QuantileInPlace, IsTheNearestRankOfASort) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(0.0, 1.0);
  std::vector<double> v(1001);
  for (double& x : v) x = d(rng);
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  for (double q : kQs) {
    std::vector<double> copy = v;
    EXPECT_EQ(quantile_in_place(copy, q), nearest_rank(sorted, q)) << q;
  }
}

// The median of an odd window is its middle sample, on a stack array, without the heap.
TEST(QuantileInPlace, MedianOfAStackWindow) {
  double w[5] = {4.0, -1.0, 9.0, 2.5, 3.0};
  testing::AllocationGuard guard;
  EXPECT_EQ(quantile_in_place(w, w + 5, 0.5), 3.0);
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace teleop::stats
