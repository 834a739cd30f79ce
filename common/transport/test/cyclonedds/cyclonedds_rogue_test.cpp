// A Fast DDS rogue process (path in TELEOP_ROGUE_WRITER) publishes malformed
// teleop_msgs::Reference payloads on domain 152, then a few valid ones. Our Cyclone
// subscriber must survive, take none of the bad ones and take every valid one afterwards;
// the valid ones also prove Fast DDS -> Cyclone interop over loopback unicast discovery.

#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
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
int run_rogue(const std::string& topic, const std::string& mode, int count, int valid_after,
              bool best_effort) {
  const char* path = std::getenv("TELEOP_ROGUE_WRITER");
  if (!path) throw std::runtime_error("TELEOP_ROGUE_WRITER is not set (run through ctest)");
  std::vector<std::string> args = {path,        "--domain", std::to_string(kDomain),
                                   "--topic",   topic,      "--mode",
                                   mode,        "--count",  std::to_string(count),
                                   "--valid-after", std::to_string(valid_after)};
  if (best_effort) args.push_back("--best-effort");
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

struct RogueCase {
  const char* mode;
  bool reliable;
};

class CycloneRogue : public ::testing::TestWithParam<RogueCase> {};

// Best effort is how the 1 kHz Reference stream runs: bad samples are dropped and the valid
// ones that follow from the same writer arrive.
//
// Reliable (found here, Cyclone 0.10.2): a DATA whose encapsulation Cyclone cannot decode
// (bad-encapsulation, garbage) is dropped as a malformed RTPS message and never
// acknowledged, so that one writer's reliable stream stalls behind it (the rogue reports
// "not acknowledged", exit 5). The subscriber itself survives and still takes from other
// writers; a truncated payload with a valid header is acknowledged and merely discarded.
TEST_P(CycloneRogue, SubscriberSurvivesAndTakesNoBadSample) {
  const RogueCase c = GetParam();
  const std::string mode = c.mode;
  std::string topic =  // Cyclone refuses '-' in topic names
      std::string("test/rogue_") + mode + (c.reliable ? "_reliable" : "_best_effort");
  for (auto& ch : topic)
    if (ch == '-') ch = '_';
  auto p = make_participant(test::loopback_config(kDomain, "victim"));
  Qos q;
  q.reliability = c.reliable ? Reliability::kReliable : Reliability::kBestEffort;
  q.depth = 256;
  EventLog events;
  auto sub = p->create_subscriber<msgs::Reference>(topic, q, events.handler());

  constexpr int kBad = 50;
  constexpr int kValid = 3;
  const int status = run_rogue(topic, mode, kBad, kValid, !c.reliable);
  ASSERT_TRUE(WIFEXITED(status)) << "rogue did not exit normally, status " << status;
  const int exit_code = WEXITSTATUS(status);
  // 3 = never matched us; 5 = reliable samples not acknowledged (see above).
  const bool stalled = c.reliable && mode != "truncated";
  if (stalled)
    EXPECT_TRUE(exit_code == 0 || exit_code == 5) << "rogue exit status " << exit_code;
  else
    EXPECT_EQ(exit_code, 0) << "rogue exit status";

  // The test means nothing unless the rogue's writer really matched our reader.
  EXPECT_TRUE(events.any([](const Event& e) {
    return e.kind == EventKind::kSubscriptionMatched && e.current_count >= 1;
  })) << "the rogue writer never matched the Cyclone reader";

  std::vector<msgs::Reference> taken;
  msgs::Reference r;
  eventually([&] {
    while (sub->take(r)) taken.push_back(r);
    return taken.size() >= static_cast<std::size_t>(kValid);
  }, stalled ? 500ms : 5s);
  std::this_thread::sleep_for(100ms);
  while (sub->take(r)) taken.push_back(r);
  std::printf("%s %s: rogue exit %d, %zu valid samples taken\n", mode.c_str(),
              c.reliable ? "reliable" : "best effort", exit_code, taken.size());
  EXPECT_LE(taken.size(), static_cast<std::size_t>(kValid)) << "a bad sample was taken";
  if (!stalled) {
    EXPECT_GE(taken.size(), 1u) << "no valid sample after the bad ones";
  }
  for (std::size_t i = 0; i < taken.size(); ++i) {
    EXPECT_EQ(taken[i].header.vehicle_id, 77u) << "a bad sample was taken";
    EXPECT_GE(taken[i].header.sequence_number, 1001u);
    EXPECT_EQ(taken[i].mode, msgs::Mode::kTrack);
    EXPECT_EQ(taken[i].p_ref_W, (std::array<double, 3>{1.0, 2.0, 3.0}));
    EXPECT_EQ(taken[i].anchor_id, 5u);
  }

  // And the reader still works for another writer.
  auto pub = p->create_publisher<msgs::Reference>(topic, q);
  ASSERT_TRUE(eventually([&] { return pub->matched_count() >= 1; }));
  const auto good = test::sample_reference(77);
  ASSERT_TRUE(pub->publish(good));
  ASSERT_TRUE(eventually([&] { return sub->take(r); }));
  EXPECT_EQ(r, good);
}

INSTANTIATE_TEST_SUITE_P(Modes, CycloneRogue,
                         ::testing::Values(RogueCase{"bad-encapsulation", false},
                                           RogueCase{"truncated", false},
                                           RogueCase{"garbage", false},
                                           RogueCase{"bad-encapsulation", true},
                                           RogueCase{"truncated", true}));

}  // namespace
}  // namespace teleop::transport
