// The neutral QoS really reaches Fast DDS: deadlines fire, incompatible pairs are reported and
// carry no data, KEEP_LAST depth and durability are honoured.

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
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

TEST_F(FastDdsQos, ManualLivelinessLostAndChangedWhenTheWriterGoesQuiet) {
  const std::string topic = "test/qos/liveliness";
  Qos q = state_qos();
  q.liveliness = LivelinessKind::kManualByTopic;
  q.liveliness_lease = std::chrono::milliseconds(200);
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, q, reader_events.handler());
  auto pub = tx_->create_publisher<msgs::Ping>(topic, q, writer_events.handler());
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  ASSERT_TRUE(pub->publish(ping(1)));  // asserts liveliness (manual by topic)
  msgs::Ping got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }));
  ASSERT_TRUE(wait_until([&] {
    for (const auto& e : reader_events.of(EventKind::kLivelinessChanged))
      if (e.current_count == 1) return true;
    return false;
  })) << "the reader never saw the writer alive";
  // Silence for longer than the lease: lost on the writer, alive count back to 0 on the reader.
  EXPECT_TRUE(wait_until([&] { return writer_events.count(EventKind::kLivelinessLost) > 0; },
                         std::chrono::seconds(5)));
  EXPECT_TRUE(wait_until(
      [&] {
        const auto changed = reader_events.of(EventKind::kLivelinessChanged);
        return !changed.empty() && changed.back().current_count == 0;
      },
      std::chrono::seconds(5)));
}

TEST_F(FastDdsQos, LifespanExpiresUntakenSamples) {
  const std::string topic = "test/qos/lifespan";
  Qos q = state_qos();
  q.depth = 10;
  q.lifespan = std::chrono::milliseconds(250);
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, q);
  auto pub = tx_->create_publisher<msgs::Ping>(topic, q);
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  for (std::uint64_t i = 1; i <= 3; ++i) ASSERT_TRUE(pub->publish(ping(i)));
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  msgs::Ping got;
  EXPECT_FALSE(sub->take(got)) << "sample " << got.header.sequence_number << " outlived its lifespan";
  // A fresh sample taken promptly still arrives (poll faster than the lifespan).
  ASSERT_TRUE(pub->publish(ping(4)));
  bool fresh = false;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  while (!fresh && std::chrono::steady_clock::now() < give_up) {
    fresh = sub->take(got);
    if (!fresh) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_TRUE(fresh);
  EXPECT_EQ(got.header.sequence_number, 4u);
}

// wire_drop_probability goes through Fast DDS's test_UDPv4Transport on the sending side: with
// intraprocess delivery and data sharing off, even a same-process pair loses samples.
TEST(FastDdsWire, DropProbabilityLosesSamplesOnTheWire) {
  auto lossy_config = loopback_config("wire_lossy");
  lossy_config.wire_drop_probability = 0.5;
  auto lossy = make_participant(lossy_config);
  auto clean = make_participant(loopback_config("wire_clean"));
  auto rx = make_participant(loopback_config("wire_rx"));
  Qos q = high_rate_qos();
  q.deadline.reset();
  q.depth = 1000;  // the reader keeps everything: only the wire may lose
  auto lossy_sub = rx->create_subscriber<msgs::Ping>("test/wire/lossy", q);
  auto clean_sub = rx->create_subscriber<msgs::Ping>("test/wire/clean", q);
  auto lossy_pub = lossy->create_publisher<msgs::Ping>("test/wire/lossy", q);
  auto clean_pub = clean->create_publisher<msgs::Ping>("test/wire/clean", q);
  ASSERT_TRUE(wait_until([&] {
    return lossy_pub->matched_count() == 1 && lossy_sub->matched_count() == 1 &&
           clean_pub->matched_count() == 1 && clean_sub->matched_count() == 1;
  }));
  constexpr int kSent = 400;
  int lossy_got = 0, clean_got = 0;
  msgs::Ping got;
  for (int i = 1; i <= kSent; ++i) {
    lossy_pub->publish(ping(static_cast<std::uint64_t>(i)));
    clean_pub->publish(ping(static_cast<std::uint64_t>(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    while (lossy_sub->take(got)) ++lossy_got;
    while (clean_sub->take(got)) ++clean_got;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  while (lossy_sub->take(got)) ++lossy_got;
  while (clean_sub->take(got)) ++clean_got;
  // Binomial(400, 0.5): 200 +- 10; the bounds are far outside that, and far from 400.
  EXPECT_GT(lossy_got, kSent / 5) << "lossy " << lossy_got << " of " << kSent;
  EXPECT_LT(lossy_got, kSent * 4 / 5) << "lossy " << lossy_got << " of " << kSent;
  EXPECT_GT(clean_got, kSent * 9 / 10) << "clean " << clean_got << " of " << kSent;
}

// Reliable over a lossy wire: the 20 ms heartbeat of state_qos() repairs every loss quickly
// (Fast DDS's default 3 s heartbeat would leave the tail missing for seconds).
TEST(FastDdsWire, ReliableRepairsLossWithTheConfiguredHeartbeat) {
  auto lossy_config = loopback_config("wire_reliable_tx");
  lossy_config.wire_drop_probability = 0.3;
  auto tx = make_participant(lossy_config);
  auto rx = make_participant(loopback_config("wire_reliable_rx"));
  Qos q = state_qos();
  q.depth = 100;
  auto sub = rx->create_subscriber<msgs::Ping>("test/wire/reliable", q);
  auto pub = tx->create_publisher<msgs::Ping>("test/wire/reliable", q);
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  constexpr std::uint64_t kSent = 50;
  std::vector<std::uint64_t> seqs;
  msgs::Ping got;
  for (std::uint64_t i = 1; i <= kSent; ++i) {
    ASSERT_TRUE(pub->publish(ping(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    while (sub->take(got)) seqs.push_back(got.header.sequence_number);
  }
  // 1.5 s = 75 heartbeat periods: generous for this machine, far below the 3 s default.
  wait_until(
      [&] {
        while (sub->take(got)) seqs.push_back(got.header.sequence_number);
        return seqs.size() >= kSent;
      },
      std::chrono::milliseconds(1500));
  ASSERT_EQ(seqs.size(), kSent);
  for (std::uint64_t i = 0; i < kSent; ++i) EXPECT_EQ(seqs[i], i + 1);
}

// A participant built from a Fast DDS XML profile still gets the neutral entity QoS and talks
// to a participant configured the neutral way.
TEST(FastDdsXml, ParticipantFromProfileTalksToLoopbackParticipant) {
  const std::string path = ::testing::TempDir() + "fastdds_profile_" +
                           std::to_string(::getpid()) + ".xml";
  {
    std::ofstream xml(path);
    xml << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>lo_udp</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>16</maxInitialPeersRange>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="teleop_test_loopback">
      <rtps>
        <name>from_xml</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>lo_udp</transport_id></userTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
        </defaultUnicastLocatorList>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
  }
  auto c = loopback_config("xml");
  c.fastdds_profiles_file = path;
  c.fastdds_participant_profile = "teleop_test_loopback";
  auto from_xml = make_participant(c);
  auto plain = make_participant(loopback_config("xml_peer"));
  EventLog reader_events;
  // Incompatible on purpose: proves the neutral QoS (reliable reader) is applied to the
  // entities of the XML participant too.
  auto strict_sub = from_xml->create_subscriber<msgs::Ping>("test/xml/strict", state_qos(),
                                                            reader_events.handler());
  Qos best_effort = high_rate_qos();
  best_effort.deadline.reset();
  auto loose_pub = plain->create_publisher<msgs::Ping>("test/xml/strict", best_effort);
  auto sub = from_xml->create_subscriber<msgs::Ping>("test/xml/data", state_qos());
  auto pub = plain->create_publisher<msgs::Ping>("test/xml/data", state_qos());
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  ASSERT_TRUE(pub->publish(ping(77)));
  msgs::Ping got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }));
  EXPECT_EQ(got.header.sequence_number, 77u);
  EXPECT_TRUE(wait_until([&] { return reader_events.count(EventKind::kIncompatibleQos) > 0; }));
  std::remove(path.c_str());

  auto unknown = loopback_config("xml_unknown_profile");
  unknown.fastdds_profiles_file = path;  // Fast DDS keeps files it has parsed
  unknown.fastdds_participant_profile = "no_such_profile";
  try {
    make_participant(unknown);
    FAIL() << "an unknown profile must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_profile"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleop::transport
