// Statistical and exact properties of the impairment model, driven on a virtual clock the
// way the lockstep runner drives it. Tolerances are >= 4 standard errors of the estimate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "link/impairment_model.hpp"
#include "msgs/messages.hpp"
#include "testing/alloc_guard.hpp"

namespace teleop::link {
namespace {

constexpr TimeNs kMs = 1000000;

struct Released {
  std::uint64_t index;
  TimeNs offer_ns;
  TimeNs release_ns;  // when it actually came out of pop_due
  bool duplicate;
};

// Offers sample k at k * period (k = 0..n-1) and pops every release exactly at its due time
// (event-driven), so measured delays are the model's, not a stepping artefact.
std::vector<Released> run(const ImpairmentConfig& config, std::size_t n, TimeNs period_ns,
                          ImpairmentCounters* counters = nullptr) {
  ImpairmentModel<std::uint64_t> model(config, 0);
  std::vector<Released> out;
  out.reserve(n + n / 4);
  auto drain_until = [&](TimeNs t) {
    for (auto next = model.next_release_ns(); next && *next <= t; next = model.next_release_ns()) {
      std::uint64_t value = 0;
      ReleaseInfo info;
      ASSERT_TRUE(model.pop_due(*next, value, &info));
      EXPECT_EQ(value, info.offer_index);
      EXPECT_EQ(info.release_ns, *next);
      out.push_back({info.offer_index, info.offer_ns, *next, info.duplicate});
    }
  };
  for (std::size_t k = 0; k < n; ++k) {
    const TimeNs t = static_cast<TimeNs>(k) * period_ns;
    drain_until(t - 1);  // releases due before this offer come out before it
    model.offer(k, t);
    drain_until(t);  // zero-delay samples come out at the offer time
  }
  drain_until(std::numeric_limits<TimeNs>::max());
  if (counters) *counters = model.counters();
  return out;
}

struct Moments {
  double mean = 0, std = 0, min = 0, max = 0;
};
Moments delay_moments(const std::vector<Released>& r) {
  Moments m;
  m.min = 1e300;
  m.max = -1e300;
  double sum = 0, sq = 0;
  for (const auto& x : r) {
    const double d = (x.release_ns - x.offer_ns) * 1e-9;
    sum += d;
    sq += d * d;
    m.min = std::min(m.min, d);
    m.max = std::max(m.max, d);
  }
  m.mean = sum / r.size();
  m.std = std::sqrt(sq / r.size() - m.mean * m.mean);
  return m;
}

ImpairmentConfig enabled() {
  ImpairmentConfig c;
  c.enabled = true;
  c.seed = 42;
  return c;
}

TEST(ImpairmentModel, DisabledIsPassThroughWithZeroDelay) {
  ImpairmentConfig c = enabled();
  c.enabled = false;
  c.delay_s = 0.5;  // ignored when disabled
  c.loss.kind = LossKind::kBernoulli;
  c.loss.p = 0.9;
  ImpairmentCounters counters;
  const auto r = run(c, 1000, kMs, &counters);
  ASSERT_EQ(r.size(), 1000u);
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(r[k].index, k);
    EXPECT_EQ(r[k].release_ns, r[k].offer_ns);
  }
  EXPECT_EQ(counters.offered, 1000u);
  EXPECT_EQ(counters.delivered, 1000u);
  EXPECT_EQ(counters.dropped_loss, 0u);
  EXPECT_EQ(counters.delay_max_s, 0.0);
}

TEST(ImpairmentModel, PopDueReleasesOnlyWhenDue) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.020;
  ImpairmentModel<int> model(c, 0);
  model.offer(7, 1 * kMs);
  int out = 0;
  EXPECT_FALSE(model.pop_due(1 * kMs, out));
  EXPECT_FALSE(model.pop_due(21 * kMs - 1, out));
  ASSERT_TRUE(model.next_release_ns().has_value());
  EXPECT_EQ(*model.next_release_ns(), 21 * kMs);
  EXPECT_TRUE(model.pop_due(21 * kMs, out));
  EXPECT_EQ(out, 7);
  EXPECT_FALSE(model.pop_due(100 * kMs, out));
  EXPECT_FALSE(model.next_release_ns().has_value());
}

TEST(ImpairmentModel, FixedDelayIsExactAndKeepsOrder) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.0375;
  ImpairmentCounters counters;
  const auto r = run(c, 5000, kMs, &counters);
  ASSERT_EQ(r.size(), 5000u);
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(r[k].index, k);
    ASSERT_EQ(r[k].release_ns - r[k].offer_ns, 37500000);
  }
  EXPECT_EQ(counters.out_of_order, 0u);
  EXPECT_NEAR(counters.mean_delay_s(), 0.0375, 1e-12);
  EXPECT_NEAR(counters.delay_max_s, 0.0375, 1e-12);
}

TEST(ImpairmentModel, NormalJitterMatchesMeanAndStd) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.050;
  c.jitter.kind = JitterKind::kNormal;
  c.jitter.a = 0.005;
  ImpairmentCounters counters;
  const auto r = run(c, 100000, kMs, &counters);
  ASSERT_EQ(r.size(), 100000u);
  const Moments m = delay_moments(r);
  std::printf("normal jitter: mean %.6f s std %.6f s (want 0.050, 0.005)\n", m.mean, m.std);
  EXPECT_NEAR(m.mean, 0.050, 1e-4);  // standard error 1.6e-5
  EXPECT_NEAR(m.std, 0.005, 1e-4);   // standard error 1.1e-5
  // The model's own statistics agree with what came out.
  EXPECT_NEAR(counters.mean_delay_s(), m.mean, 1e-9);
  EXPECT_NEAR(counters.std_delay_s(), m.std, 1e-7);
  EXPECT_NEAR(counters.delay_max_s, m.max, 1e-9);
  // 5 ms jitter at a 1 ms period must reorder; the counter sees it.
  EXPECT_GT(counters.out_of_order, 1000u);
}

TEST(ImpairmentModel, UniformJitterStaysInBandWithRightStd) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.020;
  c.jitter.kind = JitterKind::kUniform;
  c.jitter.a = 0.010;
  const auto r = run(c, 100000, kMs);
  const Moments m = delay_moments(r);
  std::printf("uniform jitter: mean %.6f std %.6f min %.6f max %.6f\n", m.mean, m.std, m.min,
              m.max);
  EXPECT_NEAR(m.mean, 0.020, 1e-4);
  EXPECT_NEAR(m.std, 0.010 / std::sqrt(3.0), 1e-4);
  EXPECT_GE(m.min, 0.010 - 1e-9);
  EXPECT_LE(m.max, 0.030 + 1e-9);
  EXPECT_LT(m.min, 0.0101);  // the band is actually used, edge to edge
  EXPECT_GT(m.max, 0.0299);
}

TEST(ImpairmentModel, JitterNeverMakesNegativeDelay) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.001;
  c.jitter.kind = JitterKind::kNormal;
  c.jitter.a = 0.010;
  const auto r = run(c, 20000, kMs);
  EXPECT_GE(delay_moments(r).min, 0.0);
}

TEST(ImpairmentModel, TraceIsReplayedCyclically) {
  const std::string path = ::testing::TempDir() + "/link_trace.txt";
  {
    std::ofstream f(path);
    f << "# one-way delays [s]\n0.010\n\n0.025\n  0.0035  \n";
  }
  ImpairmentConfig c = enabled();
  c.delay_s = 0.001;
  c.jitter.kind = JitterKind::kTrace;
  c.jitter.trace_file = path;
  const auto r = run(c, 9, 100 * kMs);  // period longer than any delay: no reordering
  ASSERT_EQ(r.size(), 9u);
  const TimeNs want[3] = {11000000, 26000000, 4500000};
  for (std::size_t k = 0; k < r.size(); ++k) {
    EXPECT_EQ(r[k].index, k);
    EXPECT_EQ(r[k].release_ns - r[k].offer_ns, want[k % 3]) << "sample " << k;
  }
}

TEST(ImpairmentModel, BernoulliLossRate) {
  ImpairmentConfig c = enabled();
  c.loss.kind = LossKind::kBernoulli;
  c.loss.p = 0.1;
  ImpairmentCounters counters;
  const auto r = run(c, 100000, kMs, &counters);
  const double rate = static_cast<double>(counters.dropped_loss) / counters.offered;
  std::printf("bernoulli: loss rate %.5f (want 0.1)\n", rate);
  EXPECT_NEAR(rate, 0.1, 0.005);  // standard error 9.5e-4
  EXPECT_EQ(r.size(), counters.offered - counters.dropped_loss);
  EXPECT_EQ(counters.delivered, r.size());
}

// Loss bursts: runs of consecutive lost sample indices.
std::vector<int> burst_lengths(const std::vector<Released>& r, std::size_t n) {
  std::vector<bool> got(n, false);
  for (const auto& x : r) got[x.index] = true;
  std::vector<int> bursts;
  int run_length = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (!got[k]) {
      ++run_length;
    } else if (run_length > 0) {
      bursts.push_back(run_length);
      run_length = 0;
    }
  }
  return bursts;
}

TEST(ImpairmentModel, GilbertElliottBurstLengthAndRateMatchTheory) {
  ImpairmentConfig c = enabled();
  c.loss.kind = LossKind::kGilbertElliott;
  c.loss.p_good_to_bad = 0.01;
  c.loss.p_bad_to_good = 0.2;
  c.loss.loss_in_good = 0.0;
  c.loss.loss_in_bad = 1.0;
  const std::size_t n = 200000;
  ImpairmentCounters counters;
  const auto r = run(c, n, kMs, &counters);
  const auto bursts = burst_lengths(r, n);
  const double mean_burst =
      std::accumulate(bursts.begin(), bursts.end(), 0.0) / static_cast<double>(bursts.size());
  const double rate = static_cast<double>(counters.dropped_loss) / n;
  const double want_rate = 0.01 / (0.01 + 0.2);
  std::printf("gilbert-elliott: %zu bursts, mean burst %.3f (want 5), rate %.5f (want %.5f)\n",
              bursts.size(), mean_burst, rate, want_rate);
  EXPECT_NEAR(mean_burst, 1.0 / 0.2, 0.5);     // standard error ~0.1
  EXPECT_NEAR(rate, want_rate, 0.1 * want_rate);  // standard error ~2.5 % of the rate
  // A Bernoulli link with the same rate would have mean burst 1 / (1 - rate) ~ 1.05.
  EXPECT_GT(mean_burst, 3.0);
}

TEST(ImpairmentModel, GilbertElliottWithPartialLossInBothStates) {
  ImpairmentConfig c = enabled();
  c.loss.kind = LossKind::kGilbertElliott;
  c.loss.p_good_to_bad = 0.05;
  c.loss.p_bad_to_good = 0.25;
  c.loss.loss_in_good = 0.02;
  c.loss.loss_in_bad = 0.6;
  ImpairmentCounters counters;
  run(c, 200000, kMs, &counters);
  const double pi_bad = 0.05 / (0.05 + 0.25);
  const double want = (1 - pi_bad) * 0.02 + pi_bad * 0.6;
  const double rate = static_cast<double>(counters.dropped_loss) / counters.offered;
  std::printf("gilbert-elliott partial: rate %.5f (want %.5f)\n", rate, want);
  EXPECT_NEAR(rate, want, 0.06 * want);
}

TEST(ImpairmentModel, DuplicationRateAndCopies) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.002;
  c.duplicate_p = 0.05;
  ImpairmentCounters counters;
  const auto r = run(c, 100000, kMs, &counters);
  const double rate = static_cast<double>(counters.duplicated) / counters.offered;
  std::printf("duplicate: rate %.5f (want 0.05)\n", rate);
  EXPECT_NEAR(rate, 0.05, 0.003);  // standard error 6.9e-4
  EXPECT_EQ(r.size(), counters.offered + counters.duplicated);
  std::size_t copies = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!r[i].duplicate) continue;
    ++copies;
    ASSERT_GT(i, 0u);  // a copy follows its original immediately, with the same release time
    EXPECT_EQ(r[i - 1].index, r[i].index);
    EXPECT_FALSE(r[i - 1].duplicate);
    EXPECT_EQ(r[i - 1].release_ns, r[i].release_ns);
  }
  EXPECT_EQ(copies, counters.duplicated);
  EXPECT_EQ(counters.out_of_order, 0u);  // a copy is not a reordering
}

TEST(ImpairmentModel, ReorderRateAndOvertaking) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.010;
  c.reorder_p = 0.1;
  c.reorder_extra_delay_s = 0.0035;
  ImpairmentCounters counters;
  const auto r = run(c, 100000, kMs, &counters);
  const double chosen = static_cast<double>(counters.reordered) / counters.offered;
  const double measured = static_cast<double>(counters.out_of_order) / counters.offered;
  std::printf("reorder: chosen %.5f, released out of order %.5f (want 0.1)\n", chosen, measured);
  EXPECT_NEAR(chosen, 0.1, 0.005);
  EXPECT_NEAR(measured, 0.1, 0.005);
  EXPECT_LE(counters.out_of_order, counters.reordered);
  // Count from the output itself: a release is out of order if a later index came out before.
  std::uint64_t late = 0, max_index = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (i > 0 && r[i].index < max_index) ++late;
    max_index = std::max(max_index, r[i].index);
  }
  EXPECT_EQ(late, counters.out_of_order);
  for (const auto& x : r) {
    const TimeNs d = x.release_ns - x.offer_ns;
    EXPECT_TRUE(d == 10000000 || d == 13500000) << d;
  }
}

TEST(ImpairmentModel, OutagesDropExactlyTheSamplesInside) {
  ImpairmentConfig c = enabled();
  c.delay_s = 0.005;
  c.outages = {{1.0, 0.25}, {3.0, 0.1}};
  const TimeNs t_start = 500 * kMs;  // windows are relative to the layer's start
  ImpairmentModel<std::uint64_t> model(c, t_start);
  std::vector<bool> got(5000, false);
  for (std::uint64_t k = 0; k < 5000; ++k) {
    model.offer(k, t_start + static_cast<TimeNs>(k) * kMs);
    std::uint64_t v;
    while (model.pop_due(t_start + static_cast<TimeNs>(k) * kMs, v)) got[v] = true;
  }
  std::uint64_t v;
  while (model.pop_due(std::numeric_limits<TimeNs>::max(), v)) got[v] = true;
  for (std::uint64_t k = 0; k < 5000; ++k) {
    const bool inside = (k >= 1000 && k < 1250) || (k >= 3000 && k < 3100);
    EXPECT_EQ(got[k], !inside) << "sample offered at " << k << " ms";
  }
  EXPECT_EQ(model.counters().dropped_outage, 350u);
  EXPECT_EQ(model.counters().dropped_loss, 0u);
  EXPECT_EQ(model.counters().delivered, 5000u - 350u);
}

ImpairmentConfig everything(std::uint64_t seed) {
  ImpairmentConfig c = enabled();
  c.seed = seed;
  c.delay_s = 0.010;
  c.jitter.kind = JitterKind::kNormal;
  c.jitter.a = 0.002;
  c.loss.kind = LossKind::kGilbertElliott;
  c.loss.p_good_to_bad = 0.02;
  c.loss.p_bad_to_good = 0.3;
  c.loss.loss_in_good = 0.01;
  c.duplicate_p = 0.02;
  c.reorder_p = 0.05;
  c.reorder_extra_delay_s = 0.004;
  c.outages = {{2.0, 0.5}};
  return c;
}

bool same(const std::vector<Released>& a, const std::vector<Released>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].index != b[i].index || a[i].release_ns != b[i].release_ns ||
        a[i].duplicate != b[i].duplicate)
      return false;
  return true;
}

TEST(ImpairmentModel, SameSeedSameDecisionsOtherSeedOther) {
  const auto a = run(everything(7), 10000, kMs);
  const auto b = run(everything(7), 10000, kMs);
  const auto other = run(everything(8), 10000, kMs);
  EXPECT_TRUE(same(a, b));
  EXPECT_FALSE(same(a, other));
}

std::vector<bool> lost_indices(const ImpairmentConfig& c, std::size_t n) {
  std::vector<bool> got(n, false);
  for (const auto& x : run(c, n, kMs)) got[x.index] = true;
  return got;
}

TEST(ImpairmentModel, FeaturesDrawFromIndependentStreams) {
  ImpairmentConfig base = everything(7);
  ImpairmentConfig more = base;
  more.duplicate_p = 0.3;
  more.reorder_p = 0.4;
  more.jitter.a = 0.0;
  more.jitter.kind = JitterKind::kNone;
  // Changing duplication, reordering and jitter leaves the loss pattern untouched.
  EXPECT_EQ(lost_indices(base, 10000), lost_indices(more, 10000));
}

TEST(ImpairmentModel, OverflowDropsInsteadOfGrowing) {
  ImpairmentConfig c = enabled();
  c.delay_s = 10.0;
  c.max_in_flight = 10;
  ImpairmentModel<int> model(c, 0);
  for (int i = 0; i < 25; ++i) model.offer(i, i * kMs);
  EXPECT_EQ(model.in_flight(), 10u);
  EXPECT_EQ(model.counters().dropped_overflow, 15u);
}

TEST(ImpairmentModel, SteadyStateDoesNotAllocate) {
  ImpairmentConfig c = everything(3);
  ImpairmentModel<msgs::Reference> model(c, 0);
  msgs::Reference r, out;
  auto step = [&](int k) {
    const TimeNs t = static_cast<TimeNs>(k) * kMs;
    r.header.sequence_number = static_cast<std::uint64_t>(k);
    model.offer(r, t);
    while (model.pop_due(t, out)) {
    }
  };
  for (int k = 0; k < 100; ++k) step(k);
  testing::AllocationGuard guard;
  for (int k = 100; k < 20000; ++k) step(k);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_GT(model.counters().delivered, 15000u);
}

TEST(ImpairmentModel, ConstructorValidates) {
  ImpairmentConfig c = enabled();
  c.duplicate_p = -0.1;
  EXPECT_THROW(ImpairmentModel<int>(c, 0), std::invalid_argument);
}

// --- validation -------------------------------------------------------------------------

std::string error_of(const ImpairmentConfig& c, const std::string& prefix = "link.impair") {
  try {
    validate(c, prefix);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(ImpairmentConfig, DefaultsAreValid) {
  EXPECT_EQ(error_of(ImpairmentConfig{}), "(accepted)");
  EXPECT_EQ(error_of(everything(1)), "(accepted)");
}

TEST(ImpairmentConfig, ErrorsNameKeyValueAndRule) {
  ImpairmentConfig c;
  c.loss.p = 1.5;
  EXPECT_EQ(error_of(c), "link.impair.loss.p = 1.5 must be in [0, 1]");
  c = {};
  c.delay_s = -0.01;
  EXPECT_EQ(error_of(c, "link.impair.reference"),
            "link.impair.reference.delay_s = -0.01 must be finite and >= 0");
  c = {};
  c.jitter.a = std::nan("");
  EXPECT_EQ(error_of(c), "link.impair.jitter.a = nan must be finite and >= 0");
  c = {};
  c.duplicate_p = 2;
  EXPECT_EQ(error_of(c), "link.impair.duplicate_p = 2 must be in [0, 1]");
  c = {};
  c.loss.loss_in_bad = -1;
  EXPECT_EQ(error_of(c), "link.impair.loss.loss_in_bad = -1 must be in [0, 1]");
  c = {};
  c.reorder_p = 0.1;
  EXPECT_EQ(error_of(c), "link.impair.reorder_extra_delay_s = 0 must be > 0 when reorder_p > 0");
  c = {};
  c.outages = {{1.0, 1.0}, {2.0, 0.0}};
  EXPECT_EQ(error_of(c), "link.impair.outages[1].duration_s = 0 must be finite and > 0");
  c = {};
  c.outages = {{-1.0, 1.0}};
  EXPECT_EQ(error_of(c), "link.impair.outages[0].start_s = -1 must be finite and >= 0");
  c = {};
  c.jitter.kind = JitterKind::kTrace;
  EXPECT_EQ(error_of(c),
            "link.impair.jitter.trace_file must be set when link.impair.jitter.kind = trace");
  c = {};
  c.loss.kind = LossKind::kGilbertElliott;
  c.loss.p_good_to_bad = 0.1;
  c.loss.p_bad_to_good = 0.0;
  EXPECT_EQ(error_of(c),
            "link.impair.loss.p_bad_to_good = 0 must be > 0 when loss.p_good_to_bad > 0 "
            "(the link would never recover)");
  c = {};
  c.max_in_flight = 0;
  EXPECT_EQ(error_of(c), "link.impair.max_in_flight = 0 must be >= 1");
}

TEST(ImpairmentConfig, DisabledConfigIsStillChecked) {
  ImpairmentConfig c;
  c.enabled = false;
  c.reorder_p = 7;
  EXPECT_EQ(error_of(c), "link.impair.reorder_p = 7 must be in [0, 1]");
}

TEST(ImpairmentConfig, TraceErrorsNameFileAndLine) {
  const std::string path = ::testing::TempDir() + "/link_bad_trace.txt";
  {
    std::ofstream f(path);
    f << "0.01\n# comment\n0.02x\n";
  }
  try {
    load_delay_trace(path);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: '0.02x' is not a number");
  }
  {
    std::ofstream f(path);
    f << "0.01\n-0.5\n";
  }
  try {
    load_delay_trace(path);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), path + ":2: delay -0.5 must be finite and >= 0 [s]");
  }
  {
    std::ofstream f(path);
    f << "# nothing\n\n";
  }
  EXPECT_THROW(load_delay_trace(path), std::invalid_argument);
  EXPECT_THROW(load_delay_trace(path + ".missing"), std::invalid_argument);
}

TEST(ImpairmentConfig, KindsParseAndRejectWithAcceptedValues) {
  EXPECT_EQ(jitter_kind_from_string("normal"), JitterKind::kNormal);
  EXPECT_EQ(loss_kind_from_string("gilbert_elliott"), LossKind::kGilbertElliott);
  EXPECT_EQ(to_string(LossKind::kBernoulli), "bernoulli");
  try {
    loss_kind_from_string("burst");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown loss kind 'burst' (expected none | bernoulli | gilbert_elliott)");
  }
  EXPECT_THROW(jitter_kind_from_string("Normal"), std::invalid_argument);
}

}  // namespace
}  // namespace teleop::link
