// A rogue second process publishes malformed payloads under the real Reference type name.
// Our Fast DDS subscriber must survive, take none of them, count each as rejected, and still
// take the valid samples sent afterwards (by the rogue itself and by a writer of ours).

#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <string>
#include <vector>

#include "test_helpers.hpp"

extern char** environ;

namespace teleop::transport {
namespace {

using fastdds_test::loopback_config;
using fastdds_test::wait_until;

constexpr int kBadCount = 5;
constexpr int kValidAfter = 2;

pid_t spawn_rogue(const std::string& topic, const std::string& mode) {
  std::vector<std::string> args = {ROGUE_WRITER_PATH, "--domain", std::to_string(TEST_DOMAIN_ID),
                                   "--topic", topic, "--mode", mode,
                                   "--count", std::to_string(kBadCount),
                                   "--valid-after", std::to_string(kValidAfter)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, ROGUE_WRITER_PATH, nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

class FastDdsRogue : public ::testing::TestWithParam<const char*> {};

TEST_P(FastDdsRogue, SubscriberSurvivesRejectsAndKeepsReceiving) {
  const std::string mode = GetParam();
  const std::string topic = "test/rogue/" + mode;
  auto participant = make_participant(loopback_config("rogue_victim"));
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

  const pid_t rogue = spawn_rogue(topic, mode);
  ASSERT_GT(rogue, 0) << "cannot start " << ROGUE_WRITER_PATH;
  std::vector<msgs::Reference> taken;
  int rogue_status = -1;
  bool rogue_done = false;
  wait_until(
      [&] {
        msgs::Reference r;
        while (sub->take(r)) taken.push_back(r);
        if (!rogue_done && waitpid(rogue, &rogue_status, WNOHANG) == rogue) rogue_done = true;
        return rogue_done && taken.size() >= static_cast<std::size_t>(kValidAfter);
      },
      std::chrono::seconds(20));
  if (!rogue_done) {
    kill(rogue, SIGKILL);
    waitpid(rogue, &rogue_status, 0);
    FAIL() << "rogue writer did not finish";
  }
  ASSERT_TRUE(WIFEXITED(rogue_status) && WEXITSTATUS(rogue_status) == 0)
      << "rogue writer failed, status " << rogue_status;

  // Only the rogue's well-formed samples came through, in order, intact.
  ASSERT_EQ(taken.size(), static_cast<std::size_t>(kValidAfter));
  for (int k = 0; k < kValidAfter; ++k) {
    EXPECT_EQ(taken[k].header.vehicle_id, 77u);
    EXPECT_EQ(taken[k].header.sequence_number, 1001u + static_cast<unsigned>(k));
    EXPECT_EQ(taken[k].p_ref_W, (std::array<double, 3>{1.0, 2.0, 3.0}));
    EXPECT_EQ(taken[k].anchor_id, 5u);
  }
  EXPECT_EQ(rejected_changes.load(), kBadCount);
  EXPECT_EQ(rejected_total.load(), kBadCount);

  // And a writer of ours still gets through afterwards.
  auto pub = participant->create_publisher<msgs::Reference>(topic, q);
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() >= 1; }));
  msgs::Reference valid;
  valid.header.sequence_number = 5000;
  ASSERT_TRUE(pub->publish(valid));
  msgs::Reference got;
  ASSERT_TRUE(wait_until([&] { return sub->take(got); }));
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
  std::vector<std::string> args = {ROGUE_WRITER_PATH, "--domain", "1", "--topic", "t",
                                   "--mode", "nonsense"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, ROGUE_WRITER_PATH, nullptr, nullptr, argv.data(), environ), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
}

}  // namespace
}  // namespace teleop::transport
