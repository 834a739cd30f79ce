// The neutral QoS really reaches Fast DDS: deadlines fire, incompatible pairs are reported and
// carry no data, KEEP_LAST depth and durability are honoured.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <vector>

#include "test_helpers.hpp"

namespace teleop::transport {
namespace {

using fastdds_test::loopback_config;
using fastdds_test::wait_until;

// Thread-safe record of the events one entity reported.
class EventLog {
 public:
  EventHandler handler() {
    return [this](const Event& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      events_.push_back(e);
    };
  }
  int count(EventKind kind) const {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& e : events_) n += e.kind == kind;
    return n;
  }
  std::vector<Event> of(EventKind kind) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Event> out;
    for (const auto& e : events_)
      if (e.kind == kind) out.push_back(e);
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Event> events_;
};

msgs::Ping ping(std::uint64_t seq) {
  msgs::Ping p;
  p.header.vehicle_id = 1;
  p.header.sequence_number = seq;
  return p;
}

class FastDdsQos : public ::testing::Test {
 protected:
  void SetUp() override {
    tx_ = make_participant(loopback_config("qos_tx"));
    rx_ = make_participant(loopback_config("qos_rx"));
  }
  std::unique_ptr<Participant> tx_;
  std::unique_ptr<Participant> rx_;
};

TEST_F(FastDdsQos, DeadlineMissedOnBothSidesWhenTheWriterStops) {
  const std::string topic = "test/qos/deadline";
  Qos q = high_rate_qos();
  q.deadline = std::chrono::milliseconds(30);
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, q, reader_events.handler());
  auto pub = tx_->create_publisher<msgs::Ping>(topic, q, writer_events.handler());
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));

  // Publish every 2 ms until samples flow, then stop.
  msgs::Ping got;
  int received = 0;
  for (int i = 1; i <= 2000 && received < 20; ++i) {
    pub->publish(ping(static_cast<std::uint64_t>(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    while (sub->take(got)) ++received;
  }
  ASSERT_GE(received, 20);
  const int reader_before = reader_events.count(EventKind::kDeadlineMissed);
  const int writer_before = writer_events.count(EventKind::kDeadlineMissed);

  // Silence: several deadline periods must each be reported.
  EXPECT_TRUE(wait_until(
      [&] { return reader_events.count(EventKind::kDeadlineMissed) >= reader_before + 3; },
      std::chrono::seconds(5)))
      << "reader deadline events: " << reader_events.count(EventKind::kDeadlineMissed);
  EXPECT_TRUE(wait_until(
      [&] { return writer_events.count(EventKind::kDeadlineMissed) >= writer_before + 3; },
      std::chrono::seconds(5)))
      << "writer deadline events: " << writer_events.count(EventKind::kDeadlineMissed);
  const auto last = reader_events.of(EventKind::kDeadlineMissed).back();
  EXPECT_EQ(last.topic, topic);
  EXPECT_GE(last.total_count, 3);
}

TEST_F(FastDdsQos, ReliableReaderAndBestEffortWriterAreIncompatibleBothWays) {
  const std::string topic = "test/qos/incompatible";
  Qos reader_q = state_qos();
  Qos writer_q = high_rate_qos();
  writer_q.deadline.reset();
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, reader_q, reader_events.handler());
  auto pub = tx_->create_publisher<msgs::Ping>(topic, writer_q, writer_events.handler());
  ASSERT_TRUE(wait_until([&] {
    return reader_events.count(EventKind::kIncompatibleQos) > 0 &&
           writer_events.count(EventKind::kIncompatibleQos) > 0;
  })) << "reader: " << reader_events.count(EventKind::kIncompatibleQos)
      << ", writer: " << writer_events.count(EventKind::kIncompatibleQos);
  EXPECT_EQ(reader_events.of(EventKind::kIncompatibleQos).front().detail, "reliability");
  EXPECT_EQ(writer_events.of(EventKind::kIncompatibleQos).front().detail, "reliability");
  EXPECT_EQ(pub->matched_count(), 0);
  EXPECT_EQ(sub->matched_count(), 0);
  for (int i = 1; i <= 20; ++i) {
    pub->publish(ping(static_cast<std::uint64_t>(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  msgs::Ping got;
  EXPECT_FALSE(sub->take(got)) << "data flowed between incompatible endpoints";
}

TEST_F(FastDdsQos, KeepLastDepthKeepsTheNewest) {
  const std::string topic = "test/qos/depth";
  Qos writer_q = state_qos();
  writer_q.depth = 10;
  Qos reader_q = state_qos();
  reader_q.depth = 3;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, reader_q);
  auto pub = tx_->create_publisher<msgs::Ping>(topic, writer_q);
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  for (std::uint64_t i = 1; i <= 10; ++i) ASSERT_TRUE(pub->publish(ping(i)));
  // Reliable over loopback: all ten arrive well within this; the reader keeps three.
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  std::vector<std::uint64_t> seqs;
  msgs::Ping got;
  while (sub->take(got)) seqs.push_back(got.header.sequence_number);
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{8, 9, 10}));
}

// Fast DDS writers default to TRANSIENT_LOCAL; ours must be volatile unless asked.
TEST_F(FastDdsQos, DurabilityIsAppliedOnWriterAndReader) {
  Qos volatile_q = state_qos();
  Qos tl_q = state_qos();
  tl_q.durability = Durability::kTransientLocal;
  tl_q.depth = 5;

  {  // volatile writer + transient-local reader: incompatible on durability
    const std::string topic = "test/qos/durability_volatile";
    EventLog reader_events;
    auto pub = tx_->create_publisher<msgs::Ping>(topic, volatile_q);
    for (std::uint64_t i = 1; i <= 3; ++i) pub->publish(ping(i));
    auto sub = rx_->create_subscriber<msgs::Ping>(topic, tl_q, reader_events.handler());
    ASSERT_TRUE(wait_until([&] { return reader_events.count(EventKind::kIncompatibleQos) > 0; }));
    EXPECT_EQ(reader_events.of(EventKind::kIncompatibleQos).front().detail, "durability");
    msgs::Ping got;
    EXPECT_FALSE(sub->take(got));
  }
  {  // transient-local pair: a late reader gets the history
    const std::string topic = "test/qos/durability_tl";
    auto pub = tx_->create_publisher<msgs::Ping>(topic, tl_q);
    for (std::uint64_t i = 1; i <= 5; ++i) ASSERT_TRUE(pub->publish(ping(i)));
    auto sub = rx_->create_subscriber<msgs::Ping>(topic, tl_q);
    std::vector<std::uint64_t> seqs;
    msgs::Ping got;
    wait_until([&] {
      while (sub->take(got)) seqs.push_back(got.header.sequence_number);
      return seqs.size() >= 5;
    });
    EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 3, 4, 5}));
  }
  {  // volatile pair: a late reader gets nothing old
    const std::string topic = "test/qos/durability_vv";
    auto pub = tx_->create_publisher<msgs::Ping>(topic, volatile_q);
    for (std::uint64_t i = 1; i <= 3; ++i) pub->publish(ping(i));
    auto sub = rx_->create_subscriber<msgs::Ping>(topic, volatile_q);
    ASSERT_TRUE(wait_until([&] { return sub->matched_count() == 1 && pub->matched_count() == 1; }));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    msgs::Ping got;
    EXPECT_FALSE(sub->take(got)) << "a volatile writer replayed old samples";
    ASSERT_TRUE(pub->publish(ping(4)));
    ASSERT_TRUE(wait_until([&] { return sub->take(got); }));
    EXPECT_EQ(got.header.sequence_number, 4u);
  }
}

TEST_F(FastDdsQos, MatchedEventsCarryTheCurrentCount) {
  const std::string topic = "test/qos/matched";
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, state_qos(), reader_events.handler());
  {
    auto pub = tx_->create_publisher<msgs::Ping>(topic, state_qos(), writer_events.handler());
    ASSERT_TRUE(wait_until([&] { return writer_events.count(EventKind::kPublicationMatched) > 0; }));
    EXPECT_EQ(writer_events.of(EventKind::kPublicationMatched).back().current_count, 1);
    ASSERT_TRUE(wait_until([&] { return sub->matched_count() == 1; }));
  }
  ASSERT_TRUE(wait_until([&] { return sub->matched_count() == 0; }));
  EXPECT_EQ(reader_events.of(EventKind::kSubscriptionMatched).back().current_count, 0);
}

}  // namespace
}  // namespace teleop::transport
