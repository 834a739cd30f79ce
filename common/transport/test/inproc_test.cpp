#include <gtest/gtest.h>

#include <atomic>

#include "transport/transport.hpp"

namespace teleop::transport {
namespace {

msgs::Reference sample_reference(std::uint64_t seq) {
  msgs::Reference r;
  r.header = {7, seq, 123456789};
  r.p_WSref = {1.0, -2.0, 3.5};
  r.q_WSref = {0.5, 0.5, 0.5, 0.5};
  r.v_ref_Sref = {0.1, 0.2, 0.3};
  r.w_ref_Sref = {-0.1, -0.2, -0.3};
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = 42;
  return r;
}

// The contract (contract_test.cpp) waits for matching as over a network; in-process matching
// and QoS checks are done by the time the creating call returns.
TEST(InProc, MatchesAndRefusesWithinTheCreatingCall) {
  auto a = make_participant(inproc_config(1));
  auto b = make_participant(inproc_config(1));
  auto sub = b->create_subscriber<msgs::Reference>("t", high_rate_qos());
  auto pub = a->create_publisher<msgs::Reference>("t", high_rate_qos());
  EXPECT_EQ(pub->matched_count(), 1);
  EXPECT_EQ(sub->matched_count(), 1);
  ASSERT_TRUE(pub->publish(sample_reference(3)));
  msgs::Reference got;
  EXPECT_TRUE(sub->take(got)) << "delivered within publish()";

  std::atomic<int> incompatible{0};
  auto on_event = [&](const Event& e) {
    if (e.kind == EventKind::kIncompatibleQos) ++incompatible;
  };
  auto strict = b->create_subscriber<msgs::Reference>("u", state_qos(), on_event);
  auto loose = a->create_publisher<msgs::Reference>("u", high_rate_qos(), on_event);
  EXPECT_EQ(incompatible.load(), 2) << "one event on each side";
  EXPECT_EQ(strict->matched_count(), 0);
}

TEST(InProc, DomainsAndTopicsDoNotCross) {
  auto a = make_participant(inproc_config(2));
  auto b = make_participant(inproc_config(3));
  auto sub_other_domain = b->create_subscriber<msgs::Reference>("t", high_rate_qos());
  auto sub_other_topic = a->create_subscriber<msgs::Reference>("u", high_rate_qos());
  auto pub = a->create_publisher<msgs::Reference>("t", high_rate_qos());
  pub->publish(sample_reference(1));
  msgs::Reference got;
  EXPECT_FALSE(sub_other_domain->take(got));
  EXPECT_FALSE(sub_other_topic->take(got));
}

TEST(Qos, ValidationNamesThePolicy) {
  Qos q;
  q.depth = 0;
  try {
    validate(q);
    FAIL() << "depth 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "qos: history depth 0 must be >= 1 for keep_last");
  }
}

TEST(InProc, RefusesASecureConfig) {
  ParticipantConfig c = inproc_config(7);
  c.security.enabled = true;
  try {
    make_participant(c);
    FAIL() << "security silently dropped";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "dds: security is enabled but vendor inproc has no DDS Security");
  }
}

TEST(Vendor, ParsesAndRejects) {
  EXPECT_EQ(vendor_from_string("cyclonedds"), Vendor::kCycloneDds);
  try {
    vendor_from_string("opendds");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown DDS vendor 'opendds' (expected fastdds | cyclonedds | inproc)");
  }
}

}  // namespace
}  // namespace teleop::transport
