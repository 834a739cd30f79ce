// The decorators over the in-process transport: real threads, real CLOCK_MONOTONIC. Timing
// bounds are generous (this machine is shared and noisy); precise lateness figures come from
// bench/release_lateness_bench.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "link/impaired_publisher.hpp"
#include "link/impaired_subscriber.hpp"
#include "stats/percentiles.hpp"
#include "wait.hpp"

namespace teleop::link {
namespace {

using namespace std::chrono_literals;

msgs::Reference reference(std::uint64_t seq) {
  msgs::Reference r;
  r.header = {3, seq, monotonic_now_ns()};
  r.p_WSref = {0.1 * seq, 0.0, 1.0};
  r.mode = msgs::Mode::kTrack;
  return r;
}

transport::Qos deep_qos() {
  transport::Qos q = transport::high_rate_qos();
  q.depth = 1000;  // the tests read after the fact; keep everything
  return q;
}

TEST(ImpairedPublisher, DisabledForwardsSynchronously) {
  auto p = transport::make_participant(transport::inproc_config(40));
  auto sub = p->create_subscriber<msgs::Reference>("t", deep_qos());
  ImpairmentConfig c;
  c.enabled = false;
  c.delay_s = 1.0;  // must not apply
  ImpairedPublisher<msgs::Reference> pub(p->create_publisher<msgs::Reference>("t", deep_qos()),
                                         c);
  EXPECT_EQ(pub.matched_count(), 1);
  EXPECT_EQ(pub.topic(), "t");
  const auto sent = reference(1);
  ASSERT_TRUE(pub.publish(sent));
  // inproc delivers in the writer's thread, so with no added latency it is already there.
  msgs::Reference got;
  ASSERT_TRUE(sub->take(got));
  EXPECT_EQ(got, sent);
  EXPECT_EQ(pub.counters().offered, 1u);
  EXPECT_EQ(pub.counters().delivered, 1u);
}

struct Arrival {
  std::uint64_t seq;
  TimeNs sent_ns;
  TimeNs arrived_ns;
};

TEST(ImpairedPublisher, DeliversWithTheConfiguredDelayAt1kHz) {
  auto p = transport::make_participant(transport::inproc_config(41));
  std::mutex mutex;
  std::vector<Arrival> arrivals;
  arrivals.reserve(400);
  // The handler runs on the release thread (inproc is synchronous): stamp arrival there.
  std::atomic<transport::Subscriber<msgs::Reference>*> sub_ptr{nullptr};
  auto on_event = [&](const transport::Event& e) {
    auto* s = sub_ptr.load();
    if (e.kind != transport::EventKind::kDataAvailable || !s) return;
    const TimeNs now = monotonic_now_ns();
    msgs::Reference r;
    std::lock_guard<std::mutex> lock(mutex);
    while (s->take(r)) arrivals.push_back({r.header.sequence_number, r.header.stamp_ns, now});
  };
  auto sub = p->create_subscriber<msgs::Reference>("t", deep_qos(), on_event);
  sub_ptr = sub.get();

  ImpairmentConfig c;
  c.enabled = true;
  c.delay_s = 0.020;
  ImpairedPublisher<msgs::Reference> pub(p->create_publisher<msgs::Reference>("t", deep_qos()),
                                         c);
  const int n = 300;
  auto next = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    next += 1ms;
    std::this_thread::sleep_until(next);
    ASSERT_TRUE(pub.publish(reference(k)));
  }
  // The last one is released 20 ms after its publish; 2 s covers a stalled release thread.
  testing::wait_until(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return arrivals.size() >= static_cast<std::size_t>(n);
      },
      2s);
  sub_ptr = nullptr;

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(arrivals.size(), static_cast<std::size_t>(n));
  std::vector<double> late_s;
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(arrivals[k].seq, static_cast<std::uint64_t>(k));  // fixed delay keeps order
    const double delay_s = (arrivals[k].arrived_ns - arrivals[k].sent_ns) * 1e-9;
    EXPECT_GE(delay_s, 0.020) << "sample " << k << " early";
    late_s.push_back(delay_s - 0.020);
  }
  const stats::Summary late = stats::summarize(late_s);  // [s]
  const ReleaseStats stats = pub.release_stats();
  std::printf("end-to-end lateness over inproc: p50 %.1f us p99 %.1f us max %.1f us; "
              "release thread mean %.1f us max %.1f us\n",
              late.p50 * 1e6, late.p99 * 1e6, late.max * 1e6, stats.mean_lateness_s() * 1e6,
              stats.lateness_max_s * 1e6);
  // Generous: the target is 100 us; a loaded 2-core VM can stall a thread for tens of ms.
  EXPECT_LT(late.p50, 0.005);
  EXPECT_LT(stats.lateness_max_s, 0.500);
  EXPECT_EQ(stats.released, static_cast<std::uint64_t>(n));
  EXPECT_EQ(stats.publish_failed, 0u);
  EXPECT_EQ(pub.counters().delivered, static_cast<std::uint64_t>(n));
}

TEST(ImpairedPublisher, LossAndDuplicationReachTheSubscriber) {
  auto p = transport::make_participant(transport::inproc_config(42));
  auto sub = p->create_subscriber<msgs::Reference>("t", deep_qos());
  ImpairmentConfig c;
  c.enabled = true;
  c.delay_s = 0.001;
  c.loss.kind = LossKind::kBernoulli;
  c.loss.p = 0.3;
  c.duplicate_p = 0.2;
  c.seed = 5;
  ImpairedPublisher<msgs::Reference> pub(p->create_publisher<msgs::Reference>("t", deep_qos()),
                                         c);
  for (int k = 0; k < 500; ++k) pub.publish(reference(k));
  // Every copy released 1 ms after its publish and published (inproc delivers within that
  // publish; `released` counts it after); 1 s covers a stalled release thread.
  ASSERT_TRUE(testing::wait_until(
      [&] { return pub.in_flight() == 0 && pub.release_stats().released == pub.counters().delivered; }, 1s))
      << pub.in_flight() << " still in flight";
  std::size_t received = 0;
  msgs::Reference r;
  while (sub->take(r)) ++received;
  const auto counters = pub.counters();
  EXPECT_EQ(counters.offered, 500u);
  EXPECT_GT(counters.dropped_loss, 100u);
  EXPECT_GT(counters.duplicated, 40u);
  EXPECT_EQ(received, 500u - counters.dropped_loss + counters.duplicated);
  EXPECT_EQ(received, counters.delivered);
}

TEST(ImpairedPublisher, DestructionWithSamplesInFlightJoinsPromptly) {
  auto p = transport::make_participant(transport::inproc_config(43));
  auto sub = p->create_subscriber<msgs::Reference>("t", deep_qos());
  ImpairmentConfig c;
  c.enabled = true;
  c.delay_s = 5.0;
  auto pub = std::make_unique<ImpairedPublisher<msgs::Reference>>(
      p->create_publisher<msgs::Reference>("t", deep_qos()), c);
  for (int k = 0; k < 10; ++k) pub->publish(reference(k));
  EXPECT_EQ(pub->in_flight(), 10u);
  const auto t0 = std::chrono::steady_clock::now();
  pub.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);  // generous; not the 5 s delay
  msgs::Reference r;
  EXPECT_FALSE(sub->take(r));  // in-flight samples die with the link
}

TEST(ImpairedPublisher, OneReleaseThreadHandlesEarlierDeadline) {
  auto p = transport::make_participant(transport::inproc_config(44));
  auto sub = p->create_subscriber<msgs::Reference>("t", deep_qos());
  // Trace: first sample 2 s, second 10 ms. The thread sleeping for the first must wake for
  // the second.
  const std::string path = ::testing::TempDir() + "/link_wake_trace.txt";
  {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("2.0\n0.010\n", f);
    std::fclose(f);
  }
  ImpairmentConfig c;
  c.enabled = true;
  c.jitter.kind = JitterKind::kTrace;
  c.jitter.trace_file = path;
  ImpairedPublisher<msgs::Reference> pub(p->create_publisher<msgs::Reference>("t", deep_qos()),
                                         c);
  pub.publish(reference(1));
  // Stimulus: time for the release thread to go to sleep until +2 s (had it not yet, it picks
  // the earlier deadline anyway and the test passes without exercising the wake-up).
  std::this_thread::sleep_for(5ms);  // stimulus, as said above
  const auto t0 = std::chrono::steady_clock::now();
  pub.publish(reference(2));
  msgs::Reference r;
  // Polled every 1 ms (the lateness is measured to the ms) for 3 s, past the 2 s deadline.
  testing::wait_until([&] { return sub->take(r); }, 3s, 1ms);
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.header.sequence_number, 2u);
  EXPECT_LT(waited_s, 1.0);  // generous; it should be ~10 ms, not 2 s
  EXPECT_GE(waited_s, 0.010);
}

TEST(ImpairedPublisher, RejectsBadPriorityAndConfigAtSetup) {
  auto p = transport::make_participant(transport::inproc_config(46));
  ImpairmentConfig c;
  c.enabled = true;
  try {
    ImpairedPublisher<msgs::Reference> pub(
        p->create_publisher<msgs::Reference>("t", deep_qos()), c, ReleaseThreadOptions{120});
    FAIL() << "priority 120 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "link release thread: sched_fifo_priority = 120 must be in [0, 99]");
  }
  c.loss.p = 3;
  EXPECT_THROW(impair(p->create_publisher<msgs::Reference>("t", deep_qos()), c),
               std::invalid_argument);
}

TEST(ImpairedSubscriber, HoldsSamplesUntilDue) {
  auto p = transport::make_participant(transport::inproc_config(45));
  ImpairmentConfig c;
  c.enabled = true;
  c.delay_s = 0.030;
  ImpairedSubscriber<msgs::Reference> sub(
      p->create_subscriber<msgs::Reference>("t", deep_qos()), c);
  auto pub = p->create_publisher<msgs::Reference>("t", deep_qos());
  EXPECT_EQ(sub.matched_count(), 1);
  const auto sent = reference(9);
  const TimeNs t_sent = monotonic_now_ns();
  pub->publish(sent);
  msgs::Reference got;
  EXPECT_FALSE(sub.take(got));  // arrived, but held
  ASSERT_TRUE(sub.wait(std::chrono::seconds(2)));
  transport::SampleInfo info;
  ASSERT_TRUE(sub.take(got, &info));
  EXPECT_EQ(got, sent);
  EXPECT_GE(info.receive_stamp_ns - t_sent, 30000000);
  EXPECT_LT(info.receive_stamp_ns - t_sent, 1000000000);  // generous
  EXPECT_FALSE(sub.take(got));
  EXPECT_FALSE(sub.wait(std::chrono::milliseconds(5)));
  EXPECT_EQ(sub.counters().delivered, 1u);
}

}  // namespace
}  // namespace teleop::link
