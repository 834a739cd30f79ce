// A Fast DDS rogue process (fastdds_rogue_writer, path in TELEOP_ROGUE_WRITER) publishes
// malformed teleop_msgs::Reference payloads on domain 152. Our Cyclone subscriber must
// survive, take none of them, and still take a valid sample afterwards.

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#include "test_support.hpp"

extern char** environ;

namespace teleop::transport {
namespace {

using namespace std::chrono_literals;
using test::EventLog;
using test::eventually;

constexpr std::uint32_t kDomain = 152;

// Runs the rogue to completion (or kills it after 15 s); returns its wait status.
int run_rogue(const std::string& topic, const std::string& mode, int count) {
  const char* path = std::getenv("TELEOP_ROGUE_WRITER");
  if (!path) throw std::runtime_error("TELEOP_ROGUE_WRITER is not set (run through ctest)");
  std::vector<std::string> args = {path,        "--domain", std::to_string(kDomain),
                                   "--topic",   topic,      "--mode",
                                   mode,        "--count",  std::to_string(count)};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, path, nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error(std::string("posix_spawn ") + path + " failed");
  int status = 0;
  for (int i = 0; i < 300; ++i) {
    if (waitpid(pid, &status, WNOHANG) == pid) return status;
    std::this_thread::sleep_for(50ms);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return status;
}

class CycloneRogue : public ::testing::TestWithParam<const char*> {};

TEST_P(CycloneRogue, SubscriberSurvivesTakesNoneAndStillReceives) {
  const std::string mode = GetParam();
  const std::string topic = "test/rogue_" + mode;
  auto p = make_participant(test::loopback_config(kDomain, "victim"));
  Qos q;  // best effort, volatile: matches whatever the rogue offers
  q.depth = 64;
  EventLog events;
  auto sub = p->create_subscriber<msgs::Reference>(topic, q, events.handler());

  const int status = run_rogue(topic, mode, 50);
  ASSERT_TRUE(WIFEXITED(status)) << "rogue did not exit normally, status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 0) << "rogue reported a failure";

  // The test means nothing unless the rogue's writer really matched our reader.
  EXPECT_TRUE(events.any([](const Event& e) {
    return e.kind == EventKind::kSubscriptionMatched && e.current_count >= 1;
  })) << "the rogue writer never matched the Cyclone reader";

  std::this_thread::sleep_for(100ms);
  msgs::Reference r;
  int bad_taken = 0;
  while (sub->take(r)) ++bad_taken;
  EXPECT_EQ(bad_taken, 0) << "malformed samples reached the application";

  auto pub = p->create_publisher<msgs::Reference>(topic, q);
  ASSERT_TRUE(eventually([&] { return pub->matched_count() >= 1; }));
  const auto good = test::sample_reference(77);
  ASSERT_TRUE(pub->publish(good));
  ASSERT_TRUE(eventually([&] { return sub->take(r); }));
  EXPECT_EQ(r, good);
}

INSTANTIATE_TEST_SUITE_P(Modes, CycloneRogue,
                         ::testing::Values("bad-encapsulation", "truncated", "garbage"));

}  // namespace
}  // namespace teleop::transport
