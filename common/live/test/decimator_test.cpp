#include "live/decimator.hpp"

#include <gtest/gtest.h>

namespace teleop::live {
namespace {

constexpr std::int64_t kMs = 1'000'000;

int admitted(Decimator& d, std::uint16_t channel, std::int64_t from_ns, std::int64_t step_ns, int n) {
  int count = 0;
  for (int i = 0; i < n; ++i) count += d.admit(channel, from_ns + i * step_ns) ? 1 : 0;
  return count;
}

TEST(Decimator, OneKilohertzTo50HzForwardsEveryTwentiethSample) {
  Decimator d(50.0);
  // 1 s of 1 kHz: 50, +1 because the half-period slack lets the second sample in half a
  // period early once (then every 20 ms).
  EXPECT_NEAR(admitted(d, 1, 0, kMs, 1000), 50, 1);
}

TEST(Decimator, JitteredStreamAveragesTheRateExactly) {
  // Samples 1 ms apart with +-0.4 ms jitter: the schedule advances by whole periods, so the
  // count over 10 s is 500 (one sample of edge quantisation at most).
  Decimator d(50.0);
  int count = 0;
  for (int i = 0; i < 10000; ++i) count += d.admit(0, i * kMs + ((i * 7919) % 9 - 4) * kMs / 10) ? 1 : 0;
  EXPECT_NEAR(count, 500, 1);
}

TEST(Decimator, JitteredStreamAtTwiceTheRateKeepsEveryOther) {
  // 100 Hz with samples up to 1 ms early or late: still 50 per second, not 33.
  Decimator d(50.0);
  int count = 0;
  for (int i = 0; i < 1000; ++i) count += d.admit(0, i * 10 * kMs + ((i % 3) - 1) * kMs) ? 1 : 0;
  EXPECT_NEAR(count, 500, 1);
}

TEST(Decimator, SlowerStreamPassesEverySample) {
  Decimator d(50.0);
  EXPECT_EQ(admitted(d, 2, 0, 40 * kMs, 100), 100);  // 25 Hz < 50 Hz
}

TEST(Decimator, ChannelsAreIndependent) {
  Decimator d(50.0);
  EXPECT_TRUE(d.admit(0, 0));
  EXPECT_TRUE(d.admit(5, 0));
  EXPECT_FALSE(d.admit(0, kMs));
  EXPECT_FALSE(d.admit(5, kMs));
}

TEST(Decimator, AfterAGapItRestartsWithoutABurst) {
  Decimator d(50.0);
  admitted(d, 0, 0, kMs, 100);
  // 1 s gap, then 1 kHz again: no catch-up burst, 50 per second as before.
  EXPECT_NEAR(admitted(d, 0, 1100 * kMs, kMs, 1000), 50, 1);
}

}  // namespace
}  // namespace teleop::live
