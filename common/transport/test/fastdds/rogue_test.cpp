// A rogue second process publishes malformed payloads under the real Reference type name.
// Our Fast DDS subscriber must survive, take none of them, count each as rejected, and still
// take the valid samples sent afterwards (by the rogue itself and by a writer of ours).

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <string>
#include <vector>

#include "process.hpp"
#include "transport_test_support.hpp"

namespace teleop::transport {
namespace {

using testing::wait_until;

constexpr int kBadCount = 5;
constexpr int kValidAfter = 2;

std::vector<std::string> rogue_args(const std::string& topic, const std::string& mode, const std::string& go_file) {
  return {"--domain",      std::to_string(TEST_DOMAIN_ID), "--topic",   topic, "--mode", mode, "--count",
          std::to_string(kBadCount), "--valid-after", std::to_string(kValidAfter), "--go-file", go_file};
}

class FastDdsRogue : public ::testing::TestWithParam<const char*> {};

TEST_P(FastDdsRogue, SubscriberSurvivesRejectsAndKeepsReceiving) {
  const std::string mode = GetParam();
  const std::string topic = "test/rogue/" + mode;
  auto participant = make_participant(test::loopback_config(Vendor::kFastDds, TEST_DOMAIN_ID, "rogue_victim"));
  std::atomic<int> rejected_changes{0};
  std::atomic<int> rejected_total{0};
  Qos q = state_qos();
  q.depth = 32;
  auto sub = participant->create_subscriber<msgs::Reference>(topic, q, [&](const Event& e) {
    if (e.kind == EventKind::kSampleRejected) {
      rejected_changes.fetch_add(e.total_count_change);
      rejected_total.store(e.total_count);
    }
  });

  const std::string dir = testing::make_temp_dir("fastdds-rogue");
  testing::ChildProcess rogue(ROGUE_WRITER_PATH, rogue_args(topic, mode, dir + "/go"), dir + "/rogue.log");
  // Both sides before the first sample: the rogue waits for its writer's match, then for go.
  ASSERT_TRUE(wait_until([&] { return sub->matched_count() >= 1 || !rogue.running(); }, testing::kDiscoveryBound));
  ASSERT_GE(sub->matched_count(), 1) << "the reader never matched the rogue writer; rogue: " << rogue.output();
  test::touch(dir + "/go");
  std::vector<msgs::Reference> taken;
  // 20 s: discovery is done; 7 samples 10 ms apart and their acknowledgements, on a loaded machine.
  wait_until(
      [&] {
        msgs::Reference r;
        while (sub->take(r)) taken.push_back(r);
        return !rogue.running() && taken.size() >= static_cast<std::size_t>(kValidAfter);
      },
      std::chrono::seconds(20));
  ASSERT_EQ(rogue.wait(std::chrono::milliseconds(0)), 0) << "rogue writer failed or did not finish: " << rogue.output();

  // Only the rogue's well-formed samples came through, in order, intact.
  ASSERT_EQ(taken.size(), static_cast<std::size_t>(kValidAfter));
  for (int k = 0; k < kValidAfter; ++k) {
    EXPECT_EQ(taken[k].header.vehicle_id, 77u);
    EXPECT_EQ(taken[k].header.sequence_number, 1001u + static_cast<unsigned>(k));
    EXPECT_EQ(taken[k].p_WSref, (std::array<double, 3>{1.0, 2.0, 3.0}));
    EXPECT_EQ(taken[k].anchor_id, 5u);
  }
  EXPECT_EQ(rejected_changes.load(), kBadCount);
  EXPECT_EQ(rejected_total.load(), kBadCount);

  // And a writer of ours still gets through afterwards.
  auto pub = participant->create_publisher<msgs::Reference>(topic, q);
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  msgs::Reference valid;
  valid.header.sequence_number = 5000;
  ASSERT_TRUE(pub->publish(valid));
  msgs::Reference got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }, test::kDeliveryBound));
  EXPECT_EQ(got.header.sequence_number, 5000u);
}

INSTANTIATE_TEST_SUITE_P(Modes, FastDdsRogue,
                         ::testing::Values("bad-encapsulation", "truncated", "garbage"),
                         [](const auto& p) {
                           std::string n = p.param;
                           for (auto& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(FastDdsRogueCli, BadUsageIsRefusedWithStatus2) {
  testing::ChildProcess rogue(ROGUE_WRITER_PATH, {"--domain", "1", "--topic", "t", "--mode", "nonsense", "--go-file", "g"});
  EXPECT_EQ(rogue.wait(std::chrono::seconds(10)), 2);
  // No go file, no wait standing in for the caller's match: refused too.
  testing::ChildProcess no_go(ROGUE_WRITER_PATH, {"--domain", "1", "--topic", "t", "--mode", "garbage"});
  EXPECT_EQ(no_go.wait(std::chrono::seconds(10)), 2);
}

}  // namespace
}  // namespace teleop::transport
