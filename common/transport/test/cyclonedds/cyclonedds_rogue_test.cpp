// A Fast DDS rogue process (path in TELEOP_ROGUE_WRITER) publishes malformed
// teleop_msgs::Reference payloads on domain 152, then a few valid ones. Our Cyclone
// subscriber must survive, take none of the bad ones and take every valid one afterwards;
// the valid ones also prove Fast DDS -> Cyclone interop over loopback unicast discovery.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "process.hpp"
#include "transport_test_support.hpp"

namespace teleop::transport {
namespace {

using namespace std::chrono_literals;
using test::EventLog;
using testing::wait_until;

constexpr std::uint32_t kDomain = 152;

// Runs the rogue: it writes once `sub` has matched its writer (each side its own view: the
// rogue waits for its writer's match, then for our go file); returns its exit code, -1 if it
// was still running 15 s after the go (then it is killed).
int run_rogue(const std::string& topic, const std::string& mode, int count, int valid_after, bool best_effort,
              bool stalls, const Subscriber<msgs::Reference>& sub) {
  const char* path = std::getenv("TELEOP_ROGUE_WRITER");
  if (!path) throw std::runtime_error("TELEOP_ROGUE_WRITER is not set (run through ctest)");
  const std::string dir = testing::make_temp_dir("cyc-rogue");
  std::vector<std::string> args = {"--domain", std::to_string(kDomain), "--topic",       topic,
                                   "--mode",   mode,                    "--count",       std::to_string(count),
                                   "--valid-after", std::to_string(valid_after), "--go-file", dir + "/go"};
  if (best_effort) args.push_back("--best-effort");
  // A stream expected to stall is never acknowledged: its wait for that is the bound alone,
  // 1 s (20 of the rogue's 50 ms heartbeats) instead of the rogue's default 10 s.
  if (stalls) args.insert(args.end(), {"--ack-timeout-ms", "1000"});
  testing::ChildProcess rogue(path, args, dir + "/rogue.log");
  if (!wait_until([&] { return sub.matched_count() >= 1 || !rogue.running(); }, testing::kDiscoveryBound) ||
      sub.matched_count() < 1) {
    ADD_FAILURE() << "the Cyclone reader never matched the rogue writer; rogue: " << rogue.output();
    return -1;
  }
  test::touch(dir + "/go");
  // 15 s: 50 bad + 3 valid samples 10 ms apart, then the rogue's own acknowledgement bound (<= 10 s).
  const int rc = rogue.wait(15s);
  std::printf("rogue: %s", rogue.output().c_str());
  return rc;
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
  auto p = make_participant(test::loopback_config(Vendor::kCycloneDds, kDomain, "victim"));
  Qos q;
  q.reliability = c.reliable ? Reliability::kReliable : Reliability::kBestEffort;
  q.depth = 256;
  EventLog events;
  auto sub = p->create_subscriber<msgs::Reference>(topic, q, events.handler());

  constexpr int kBad = 50;
  constexpr int kValid = 3;
  const bool stalled = c.reliable && mode != "truncated";
  const int exit_code = run_rogue(topic, mode, kBad, kValid, !c.reliable, stalled, *sub);
  ASSERT_NE(exit_code, -1) << "rogue did not exit normally";
  // 3 = never matched us; 5 = reliable samples not acknowledged (see above).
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
  // The valid samples follow the bad ones from one writer, in order: once they are in, nothing
  // is left to come. A stalled reliable stream is not waited for (the rogue already gave up
  // waiting for its acknowledgements): take what there is, once.
  wait_until(
      [&] {
        while (sub->take(r)) taken.push_back(r);
        return taken.size() >= static_cast<std::size_t>(kValid);
      },
      stalled ? 0ms : test::kDeliveryBound);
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
    EXPECT_EQ(taken[i].p_WSref, (std::array<double, 3>{1.0, 2.0, 3.0}));
    EXPECT_EQ(taken[i].anchor_id, 5u);
  }

  // And the reader still works for another writer.
  auto pub = p->create_publisher<msgs::Reference>(topic, q);
  ASSERT_TRUE(wait_until([&] { return pub->matched_count() >= 1; }, testing::kDiscoveryBound));
  const auto good = test::sample_reference(77);
  // Re-sent every poll: a best effort sample that meets the reader before it has matched
  // this writer is dropped.
  ASSERT_TRUE(wait_until(
      [&] {
        pub->publish(good);
        return sub->take(r);
      },
      test::kDeliveryBound));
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
