// Fast DDS participant and entity setup: what only this backend does (the neutral contract is
// ../contract_test.cpp). Loopback UDP, shared memory and intraprocess delivery off.

#include <gtest/gtest.h>

#include <stdexcept>

#include "transport_test_support.hpp"

namespace teleop::transport {
namespace {

ParticipantConfig loopback_config(const std::string& name) {
  return test::loopback_config(Vendor::kFastDds, TEST_DOMAIN_ID, name);
}

// A writer and a reader on one name in one participant share the Topic; the type must agree.
TEST(FastDdsSetup, SameParticipantSharesTopicAndRefusesAnotherType) {
  auto p = make_participant(loopback_config("shared"));
  const std::string topic = "test/setup/shared";
  auto sub = p->create_subscriber<msgs::Reference>(topic, state_qos());
  auto pub = p->create_publisher<msgs::Reference>(topic, state_qos());
  try {
    auto wrong = p->create_publisher<msgs::Feedback>(topic, state_qos());
    FAIL() << "a Feedback writer on a Reference topic must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(topic), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("teleop_msgs::Reference"), std::string::npos) << e.what();
  }
  // The refused writer left the shared topic usable (intraprocess delivery off: over the wire).
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_TRUE(pub->publish(test::sample_reference(1)));
  msgs::Reference got;
  ASSERT_TRUE(testing::wait_until([&] { return sub->take(got); }, test::kDeliveryBound));
  EXPECT_TRUE(got == test::sample_reference(1));
}

// The participant may be destroyed before its entities: they keep the vendor objects alive.
TEST(FastDdsLifetime, EntitiesOutliveTheirParticipant) {
  auto p = make_participant(loopback_config("lifetime"));
  auto pub = p->create_publisher<msgs::Ping>("test/lifetime", high_rate_qos());
  auto sub = p->create_subscriber<msgs::Ping>("test/lifetime", high_rate_qos());
  p.reset();
  EXPECT_TRUE(pub->publish(test::sample_ping(1)));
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
