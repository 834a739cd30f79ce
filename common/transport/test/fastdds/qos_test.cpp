// Fast DDS only: QoS the contract suite (../contract_test.cpp) does not cover for every backend
// (manual liveliness, lifespan), the vendor's wire loss hook, and XML profiles.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>

#include "transport_test_support.hpp"

namespace teleop::transport {
namespace {

using test::EventLog;
using test::kDeliveryBound;
using testing::kDiscoveryBound;
using testing::wait_until;

ParticipantConfig loopback_config(const std::string& name) {
  return test::loopback_config(Vendor::kFastDds, TEST_DOMAIN_ID, name);
}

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

TEST_F(FastDdsQos, ManualLivelinessLostAndChangedWhenTheWriterGoesQuiet) {
  const std::string topic = "test/qos/liveliness";
  Qos q = state_qos();
  q.liveliness = LivelinessKind::kManualByTopic;
  q.liveliness_lease = std::chrono::milliseconds(200);
  EventLog reader_events, writer_events;
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, q, reader_events.handler());
  auto pub = tx_->create_publisher<msgs::Ping>(topic, q, writer_events.handler());
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(pub->publish(ping(1)));  // asserts liveliness (manual by topic)
  msgs::Ping got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }, kDeliveryBound));
  ASSERT_TRUE(wait_until(
      [&] {
        for (const auto& e : reader_events.of(EventKind::kLivelinessChanged))
          if (e.current_count == 1) return true;
        return false;
      },
      kDeliveryBound))
      << "the reader never saw the writer alive";
  // Silence for longer than the lease: lost on the writer, alive count back to 0 on the reader
  // (5 s: 25 leases, for a loaded machine).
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
  Qos forever = q;  // Fast DDS expires samples by the reader's own lifespan
  forever.lifespan.reset();
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, q);
  // The witness keeps the samples: once it has them, so has the reader under test (one
  // participant, one receive), and they are no older than that moment.
  auto witness = rx_->create_subscriber<msgs::Ping>(topic, forever);
  auto pub = tx_->create_publisher<msgs::Ping>(topic, q);
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 2 && witness->matched_count() == 1; }, kDiscoveryBound));
  for (std::uint64_t i = 1; i <= 3; ++i) ASSERT_TRUE(pub->publish(ping(i)));
  int witnessed = 0;
  msgs::Ping got;
  ASSERT_TRUE(wait_until(
      [&] {
        while (witness->take(got)) ++witnessed;
        return witnessed == 3;
      },
      kDeliveryBound));
  // The samples age past their lifespan, with as much again of margin.
  std::this_thread::sleep_for(2 * *q.lifespan);  // stimulus: the ageing under test
  EXPECT_FALSE(sub->take(got)) << "sample " << got.header.sequence_number << " outlived its lifespan";
  // A fresh sample taken promptly still arrives: polled every 1 ms for 200 ms, inside the
  // 250 ms lifespan.
  ASSERT_TRUE(pub->publish(ping(4)));
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }, std::chrono::milliseconds(200), std::chrono::milliseconds(1)));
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
  ASSERT_EQ(test::wait_matched(*lossy_pub, *lossy_sub), "") << "lossy";
  ASSERT_EQ(test::wait_matched(*clean_pub, *clean_sub), "") << "clean";
  constexpr int kSent = 400;
  int lossy_got = 0, clean_got = 0;
  std::uint64_t clean_last = 0;
  msgs::Ping got;
  const auto drain = [&] {
    while (lossy_sub->take(got)) ++lossy_got;
    while (clean_sub->take(got)) ++clean_got, clean_last = got.header.sequence_number;
  };
  for (int i = 1; i <= kSent; ++i) {
    lossy_pub->publish(ping(static_cast<std::uint64_t>(i)));
    clean_pub->publish(ping(static_cast<std::uint64_t>(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));  // stimulus: a 1 kHz stream
    drain();
  }
  // The tail: the clean stream's last sample left with the lossy one's; once it is in, the
  // lossy tail has landed or was lost (2 s bound: best effort may lose the clean last too).
  wait_until(
      [&] {
        drain();
        return clean_last == static_cast<std::uint64_t>(kSent);
      },
      std::chrono::milliseconds(2000));
  drain();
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
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  constexpr std::uint64_t kSent = 50;
  std::vector<std::uint64_t> seqs;
  msgs::Ping got;
  for (std::uint64_t i = 1; i <= kSent; ++i) {
    ASSERT_TRUE(pub->publish(ping(i)));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // stimulus: a 500 Hz stream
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
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(pub->publish(ping(77)));
  msgs::Ping got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }, kDeliveryBound));
  EXPECT_EQ(got.header.sequence_number, 77u);
  EXPECT_TRUE(wait_until([&] { return reader_events.count(EventKind::kIncompatibleQos) > 0; }, kDiscoveryBound));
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
