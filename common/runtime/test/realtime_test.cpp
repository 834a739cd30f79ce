#include <gtest/gtest.h>

#include <thread>

#include "runtime/dds_bridge.hpp"
#include "runtime/realtime_loop.hpp"
#include "runtime/spsc_queue.hpp"
#include "runtime/triple_buffer.hpp"
#include "wait.hpp"

namespace teleop::runtime {
namespace {

using namespace std::chrono_literals;

struct Big {
  std::array<std::uint64_t, 32> v{};
};

TEST(TripleBuffer, ReaderSeesOnlyNewValuesAndNeverATornOne) {
  TripleBuffer<Big> buf;
  Big out;
  EXPECT_FALSE(buf.read(out));
  constexpr std::uint64_t kLast = 200000;
  std::thread writer([&] {
    Big b;
    for (std::uint64_t i = 1; i <= kLast; ++i) {
      b.v.fill(i);
      buf.write(b);
    }
  });
  std::uint64_t last = 0, reads = 0;
  while (last < kLast) {
    if (!buf.read(out)) continue;
    ++reads;
    for (auto x : out.v) ASSERT_EQ(x, out.v[0]) << "torn read";
    ASSERT_GT(out.v[0], last) << "value went backwards or repeated";
    last = out.v[0];
  }
  writer.join();
  EXPECT_EQ(last, kLast);  // the newest value always gets through
  EXPECT_FALSE(buf.read(out));  // and nothing is read twice
  EXPECT_GE(reads, 1u);
  EXPECT_EQ(buf.writes(), kLast);
}

TEST(SpscQueue, KeepsOrderAndReportsFull) {
  SpscQueue<int> q(4);
  EXPECT_EQ(q.capacity(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.push(i));
  EXPECT_FALSE(q.push(99));
  int v;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(q.pop(v));
}

TEST(SpscQueue, TransfersEverythingAcrossThreads) {
  SpscQueue<std::uint64_t> q(64);
  constexpr std::uint64_t kN = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN;)
      if (q.push(i)) ++i;
  });
  std::uint64_t expected = 0, v;
  while (expected < kN) {
    if (q.pop(v)) {
      ASSERT_EQ(v, expected++);
    }
  }
  producer.join();
}

TEST(RealtimeLoop, RunsAtTheConfiguredRateOnAbsoluteDeadlines) {
  RealtimeConfig cfg;
  cfg.rate_hz = 1000;
  RealtimeLoop loop(cfg);
  std::atomic<std::uint64_t> calls{0};
  std::int64_t first_deadline = 0, last_deadline = 0;
  std::uint64_t last_index = 0;
  loop.start([&](const Tick& t) {
    if (calls == 0) first_deadline = t.deadline_ns;
    last_deadline = t.deadline_ns;
    last_index = t.index;
    ++calls;
  });
  std::this_thread::sleep_for(500ms);  // stimulus: the run whose rate is measured
  loop.stop();
  // Deadlines are exactly index periods apart whatever the wake-up jitter was.
  EXPECT_EQ(last_deadline - first_deadline, static_cast<std::int64_t>(last_index) * 1'000'000);
  // ~500 cycles; generous bounds for a loaded 2-core machine.
  EXPECT_GT(calls.load(), 300u);
  EXPECT_LT(calls.load(), 700u);
  EXPECT_EQ(loop.stats().cycles, calls.load());
}

TEST(RealtimeLoop, OverrunsAreCountedAndMissedCyclesSkipped) {
  RealtimeConfig cfg;
  cfg.rate_hz = 1000;
  RealtimeLoop loop(cfg);
  std::atomic<int> n{0};
  loop.start([&](const Tick&) {
    if (n++ == 10) std::this_thread::sleep_for(std::chrono::microseconds(5500));  // stimulus: the overrun
  });
  // The step after the overrun has run, so the loop has counted it (stats_ are updated before
  // the next step); ~16 ms idle, 5 s covers a loaded machine.
  EXPECT_TRUE(testing::wait_until([&] { return n.load() >= 12; }, 5s));
  loop.stop();
  EXPECT_GE(loop.stats().overruns, 1u);
  EXPECT_GE(loop.stats().missed_cycles, 5u);
}

TEST(RealtimeLoop, RefusedPriorityIsAWarningNotAFailure) {
  RealtimeConfig cfg;
  cfg.fifo_priority = 99;
  cfg.cpu = 0;
  RealtimeLoop loop(cfg);
  std::atomic<int> n{0};
  loop.start([&](const Tick&) { ++n; });
  testing::wait_until([&] { return n.load() > 0; }, 5s);  // one 1 ms period idle; 5 s: a loaded machine
  loop.stop();
  EXPECT_GT(n.load(), 0);  // ran whether or not SCHED_FIFO was granted
}

}  // namespace
}  // namespace teleop::runtime
