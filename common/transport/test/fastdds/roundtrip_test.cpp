// Every message type through Publisher/Subscriber of the Fast DDS backend, over loopback UDP
// between two participants of one process (shared memory and intraprocess delivery off).

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>

#include "test_helpers.hpp"

namespace teleop::transport {
namespace {

using fastdds_test::loopback_config;
using fastdds_test::wait_until;

std::int64_t system_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

msgs::SampleHeader header(std::uint64_t seq) { return {7, seq, 1'000'000'000LL * 3 + 17}; }

msgs::Reference make_reference() {
  msgs::Reference m;
  m.header = header(11);
  m.p_ref_W = {1.5, -2.25, 3.125};
  m.q_W_Sref = {0.5, -0.5, 0.5, -0.5};
  m.v_ref_S = {0.1, 0.2, -0.3};
  m.w_ref_S = {-0.4, 0.5, 0.6};
  m.mode = msgs::Mode::kTrack;
  m.anchor_id = 4242;
  return m;
}

msgs::Feedback make_feedback() {
  msgs::Feedback m;
  m.header = header(12);
  m.wrench_ext_S = {1, -2, 3, -4, 5, -6.5};
  m.in_contact = true;
  m.echo_sequence = 99;
  m.echo_stamp_ns = -123456789;
  m.echo_held_ns = 555;
  return m;
}

msgs::VehicleState make_state() {
  msgs::VehicleState m;
  m.header = header(13);
  m.p_W_S = {10, 20, -30};
  m.q_W_S = {0.0, 1.0, 0.0, 0.0};
  m.v_W = {0.25, 0.5, 0.75};
  m.w_S = {-1, -2, -3};
  m.wrench_ext_S = {6, 5, 4, 3, 2, 1};
  m.mode = msgs::Mode::kTrack;
  m.anchor_id = 3;
  m.references_valid = 1'000'000'000'000ULL;
  m.references_rejected = 17;
  m.reference_timeouts = 2;
  m.deadline_missed = 5;
  m.r_ST_S = {0.6, 0.0, -0.12};
  return m;
}

msgs::Ping make_ping() {
  msgs::Ping m;
  m.header = header(14);
  m.echo_sequence = 0xFFFFFFFFFFFFFFF0ULL;
  m.echo_stamp_ns = 987654321012345LL;
  return m;
}

class FastDdsRoundTrip : public ::testing::Test {
 protected:
  void SetUp() override {
    tx_ = make_participant(loopback_config("roundtrip_tx"));
    rx_ = make_participant(loopback_config("roundtrip_rx"));
    ASSERT_EQ(tx_->vendor(), Vendor::kFastDds);
  }

  // Publishes `sent` until the reader has it (reliable, so one publish suffices once both
  // sides have matched) and checks every field and the sample info.
  template <class T>
  void round_trip(const std::string& stream, const T& sent) {
    const std::string topic = "test/roundtrip/" + stream;
    auto sub = rx_->create_subscriber<T>(topic, state_qos());
    auto pub = tx_->create_publisher<T>(topic, state_qos());
    ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }))
        << topic << ": writer and reader never matched";
    const std::int64_t before_ns = system_ns();
    ASSERT_TRUE(pub->publish(sent));
    T got{};
    SampleInfo info;
    ASSERT_TRUE(wait_until([&] { return sub->take(got, &info); })) << topic << ": no sample";
    EXPECT_TRUE(got == sent) << topic << ": a field changed on the way";
    EXPECT_NE(info.writer_id, 0u);
    // Source stamp: the writer's system clock at write (same host here; 5 s of slack).
    EXPECT_GE(info.source_stamp_ns, before_ns - 5'000'000'000LL);
    EXPECT_LE(info.source_stamp_ns, system_ns() + 5'000'000'000LL);
    EXPECT_GT(info.receive_stamp_ns, 0);
    EXPECT_FALSE(sub->take(got, &info)) << topic << ": one publish, one sample";

    // A second sample from the same writer carries the same writer id; another writer a
    // different one.
    T second = sent;
    second.header.sequence_number += 1;
    ASSERT_TRUE(pub->publish(second));
    SampleInfo info2;
    ASSERT_TRUE(wait_until([&] { return sub->take(got, &info2); }));
    EXPECT_EQ(got.header.sequence_number, second.header.sequence_number);
    EXPECT_EQ(info2.writer_id, info.writer_id);
    EXPECT_GE(info2.receive_stamp_ns, info.receive_stamp_ns);

    auto other = tx_->create_publisher<T>(topic, state_qos());
    ASSERT_TRUE(wait_until([&] { return sub->matched_count() == 2; }));
    ASSERT_TRUE(other->publish(sent));
    SampleInfo info3;
    ASSERT_TRUE(wait_until([&] { return sub->take(got, &info3); }));
    EXPECT_NE(info3.writer_id, info.writer_id);
  }

  std::unique_ptr<Participant> tx_;
  std::unique_ptr<Participant> rx_;
};

TEST_F(FastDdsRoundTrip, Reference) { round_trip("reference", make_reference()); }
TEST_F(FastDdsRoundTrip, Feedback) { round_trip("feedback", make_feedback()); }
TEST_F(FastDdsRoundTrip, VehicleState) { round_trip("vehicle_state", make_state()); }
TEST_F(FastDdsRoundTrip, Ping) { round_trip("ping", make_ping()); }

TEST_F(FastDdsRoundTrip, WaitWakesOnDataAndTimesOutWithout) {
  const std::string topic = "test/roundtrip/wait";
  auto sub = rx_->create_subscriber<msgs::Ping>(topic, high_rate_qos());
  auto pub = tx_->create_publisher<msgs::Ping>(topic, high_rate_qos());
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  EXPECT_FALSE(sub->wait(std::chrono::milliseconds(50)));
  msgs::Ping got;
  // Best effort: publish until one arrives.
  bool woke = false;
  for (int i = 0; i < 50 && !woke; ++i) {
    pub->publish(make_ping());
    woke = sub->wait(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(woke);
  EXPECT_TRUE(sub->take(got));
  EXPECT_TRUE(got == make_ping());
}

// A writer and a reader on one name in one participant share the Topic; the type must agree.
TEST_F(FastDdsRoundTrip, SameParticipantSharesTopicAndRefusesAnotherType) {
  const std::string topic = "test/roundtrip/shared";
  auto sub = tx_->create_subscriber<msgs::Reference>(topic, state_qos());
  auto pub = tx_->create_publisher<msgs::Reference>(topic, state_qos());
  try {
    auto wrong = tx_->create_publisher<msgs::Feedback>(topic, state_qos());
    FAIL() << "a Feedback writer on a Reference topic must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(topic), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("teleop_msgs::Reference"), std::string::npos) << e.what();
  }
  // With intraprocess delivery off the local pair still matches over the wire.
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() == 1 && sub->matched_count() == 1; }));
  ASSERT_TRUE(pub->publish(make_reference()));
  msgs::Reference got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }));
  EXPECT_TRUE(got == make_reference());
}

// The participant may be destroyed before its entities: they keep the vendor objects alive.
TEST(FastDdsLifetime, EntitiesOutliveTheirParticipant) {
  auto p = make_participant(loopback_config("lifetime"));
  auto pub = p->create_publisher<msgs::Ping>("test/lifetime", high_rate_qos());
  auto sub = p->create_subscriber<msgs::Ping>("test/lifetime", high_rate_qos());
  p.reset();
  EXPECT_TRUE(pub->publish(make_ping()));
  msgs::Ping got;
  sub->take(got);  // may or may not have arrived; must not crash
  pub.reset();
  sub.reset();
}

TEST(FastDdsSetup, ErrorsNameWhatFailed) {
  auto c = loopback_config("bad_peer");
  c.peers = {"not-an-address"};
  try {
    make_participant(c);
    FAIL() << "a bad peer must be refused";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("not-an-address"), std::string::npos) << e.what();
  }
  auto x = loopback_config("bad_xml");
  x.fastdds_profiles_file = "/nonexistent/profiles.xml";
  x.fastdds_participant_profile = "p";
  try {
    make_participant(x);
    FAIL() << "a missing XML file must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profiles.xml"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace teleop::transport
