// The outage schedule starts at the event it measures (impairment_config.hpp, Outage): at a
// given origin (the lockstep runner), at start_schedule() (the model), at the first sample
// offered once the writer has matched (ImpairedPublisher) or at the first sample received
// (ImpairedSubscriber); before that its clock reads 0.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "link/impaired_publisher.hpp"
#include "link/impaired_subscriber.hpp"
#include "link/impairment_model.hpp"

namespace teleop::link {
namespace {

constexpr TimeNs kMs = 1'000'000;

ImpairmentConfig with_outage(double start_s, double duration_s) {
  ImpairmentConfig c;
  c.enabled = true;
  c.outages = {{start_s, duration_s}};
  return c;
}

// Offers one sample per ms in [from_ms, to_ms) and returns which ones were released.
std::vector<bool> offer_each_ms(ImpairmentModel<std::int64_t>& m, std::int64_t from_ms, std::int64_t to_ms) {
  std::vector<bool> got(static_cast<std::size_t>(to_ms - from_ms), false);
  for (std::int64_t k = from_ms; k < to_ms; ++k) m.offer(k, k * kMs);
  std::int64_t v;
  while (m.pop_due(to_ms * kMs, v)) got[static_cast<std::size_t>(v - from_ms)] = true;
  return got;
}

TEST(OutageSchedule, WaitsForItsStartThenCountsFromIt) {
  ImpairmentModel<std::int64_t> m(with_outage(0.5, 0.25), std::nullopt);
  EXPECT_FALSE(m.schedule_start_ns());
  // 2 s before the start: the schedule's clock reads 0, outside [0.5, 0.75) s.
  for (bool got : offer_each_ms(m, 0, 2000)) EXPECT_TRUE(got);
  m.start_schedule(3000 * kMs);
  ASSERT_TRUE(m.schedule_start_ns());
  EXPECT_EQ(*m.schedule_start_ns(), 3000 * kMs);
  const auto got = offer_each_ms(m, 3000, 4000);
  for (std::int64_t k = 0; k < 1000; ++k) EXPECT_EQ(got[k], k < 500 || k >= 750) << k << " ms after the start";
  EXPECT_EQ(m.counters().dropped_outage, 250u);
}

TEST(OutageSchedule, AnOutageFromZeroAlsoCoversTheTimeBeforeTheStart) {
  // {start_s: 0, duration_s: 1}: down from the beginning, whenever the event comes.
  ImpairmentModel<std::int64_t> m(with_outage(0.0, 1.0), std::nullopt);
  for (bool got : offer_each_ms(m, 0, 500)) EXPECT_FALSE(got);
  m.start_schedule(2000 * kMs);
  const auto got = offer_each_ms(m, 2000, 3500);
  for (std::int64_t k = 0; k < 1500; ++k) EXPECT_EQ(got[k], k >= 1000) << k << " ms after the start";
  EXPECT_EQ(m.counters().dropped_outage, 1500u);
}

TEST(OutageSchedule, TheFirstStartCounts) {
  ImpairmentModel<std::int64_t> m(with_outage(1.0, 1.0), std::nullopt);
  m.start_schedule(5 * kMs);
  m.start_schedule(900 * kMs);
  EXPECT_EQ(*m.schedule_start_ns(), 5 * kMs);
  // A given origin is a started schedule (the lockstep runner's virtual t = 0).
  ImpairmentModel<std::int64_t> given(with_outage(1.0, 1.0), 0);
  given.start_schedule(900 * kMs);
  EXPECT_EQ(*given.schedule_start_ns(), 0);
}

msgs::Reference reference(std::uint64_t seq) {
  msgs::Reference r;
  r.header = {3, seq, monotonic_now_ns()};
  r.mode = msgs::Mode::kTrack;
  return r;
}

TEST(OutageSchedule, PublisherStartsAtTheFirstSampleOnceMatched) {
  auto p = transport::make_participant(transport::inproc_config(45));
  ImpairedPublisher<msgs::Reference> pub(p->create_publisher<msgs::Reference>("t", transport::high_rate_qos()),
                                         with_outage(10.0, 1.0));
  // Written with no reader: the schedule has not started, whatever time passes.
  ASSERT_EQ(pub.matched_count(), 0);
  for (std::uint64_t k = 1; k <= 5; ++k) ASSERT_TRUE(pub.publish(reference(k)));
  EXPECT_FALSE(pub.schedule_start_ns());
  // Matched: the next sample starts it.
  auto sub = p->create_subscriber<msgs::Reference>("t", transport::high_rate_qos());
  ASSERT_EQ(pub.matched_count(), 1);
  EXPECT_FALSE(pub.schedule_start_ns()) << "matching alone is no sample";
  EXPECT_EQ(pub.counters().schedule_start_ns, -1) << "the summary's figure before the start";
  const TimeNs before = monotonic_now_ns();
  ASSERT_TRUE(pub.publish(reference(6)));
  const TimeNs after = monotonic_now_ns();
  ASSERT_TRUE(pub.schedule_start_ns());
  EXPECT_GE(*pub.schedule_start_ns(), before);
  EXPECT_LE(*pub.schedule_start_ns(), after);
  ASSERT_TRUE(pub.publish(reference(7)));
  EXPECT_LE(*pub.schedule_start_ns(), after) << "a later sample moved the start";
  EXPECT_EQ(pub.counters().schedule_start_ns, *pub.schedule_start_ns()) << "the summary's figure";
}

TEST(OutageSchedule, SubscriberStartsAtTheFirstSampleReceived) {
  auto p = transport::make_participant(transport::inproc_config(46));
  ImpairedSubscriber<msgs::Reference> sub(p->create_subscriber<msgs::Reference>("t", transport::high_rate_qos()),
                                          with_outage(1.0, 1.0));
  auto pub = p->create_publisher<msgs::Reference>("t", transport::high_rate_qos());
  msgs::Reference got;
  EXPECT_FALSE(sub.take(got));
  EXPECT_FALSE(sub.schedule_start_ns()) << "matched, but nothing received yet";
  ASSERT_TRUE(pub->publish(reference(1)));
  const TimeNs before = monotonic_now_ns();
  ASSERT_TRUE(sub.take(got));  // no delay configured: due at once
  const TimeNs after = monotonic_now_ns();
  ASSERT_TRUE(sub.schedule_start_ns());
  EXPECT_GE(*sub.schedule_start_ns(), before);
  EXPECT_LE(*sub.schedule_start_ns(), after);
}

}  // namespace
}  // namespace teleop::link
