// runtime::Inbox over the in-process transport: what reaches the 1 kHz thread when two
// writers publish References for the same vehicle (safety::WriterSession wired with the
// receive clock and the transport's writer ids).
#include <gtest/gtest.h>

#include <chrono>
#include <thread>
#include <vector>

#include "runtime/dds_bridge.hpp"

namespace teleop::runtime {
namespace {

using namespace std::chrono_literals;

msgs::Reference reference(std::uint64_t seq, std::uint32_t anchor) {
  msgs::Reference r;
  r.header = {1, seq, monotonic_ns()};
  r.q_WSref = {1, 0, 0, 0};
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = anchor;
  return r;
}

std::vector<std::uint32_t> drained_anchors(Inbox<msgs::Reference, safety::ReferenceLimits>& inbox) {
  std::vector<std::uint32_t> out;
  inbox.drain([&](const Received<msgs::Reference>& r) { out.push_back(r.sample.anchor_id); });
  return out;
}

TEST(Inbox, ASecondWriterReachesNothingUntilTheSessionWriterFallsSilent) {
  auto vehicle = transport::make_participant(transport::inproc_config(11));
  auto station = transport::make_participant(transport::inproc_config(11));
  auto stranger = transport::make_participant(transport::inproc_config(11));
  constexpr std::int64_t kHandoverNs = 300'000'000;  // 300 ms: far above any stall of this loop
  Inbox<msgs::Reference, safety::ReferenceLimits> inbox(*vehicle, "teleop/v1/reference",
                                                        transport::high_rate_qos(), 1, {}, {kHandoverNs});
  auto legit = station->create_publisher<msgs::Reference>("teleop/v1/reference", transport::high_rate_qos());
  auto rogue = stranger->create_publisher<msgs::Reference>("teleop/v1/reference", transport::high_rate_qos());

  // Interleaved at ~1 kHz: only the session writer's samples are queued.
  for (std::uint64_t k = 1; k <= 50; ++k) {
    ASSERT_TRUE(legit->publish(reference(k, 7)));
    ASSERT_TRUE(rogue->publish(reference(1000 + k, 99)));
    std::this_thread::sleep_for(1ms);  // stimulus: the 1 kHz stream
  }
  const auto first = drained_anchors(inbox);
  EXPECT_EQ(first.size(), 50u);
  for (const auto a : first) EXPECT_EQ(a, 7u) << "a rogue sample reached the control thread";
  EXPECT_EQ(inbox.rejected(safety::Verdict::kForeignWriter), 50u);
  EXPECT_EQ(inbox.writer_sessions(), 1u);

  // The station goes quiet (a crash); the second writer is heard after the handover time.
  std::this_thread::sleep_for(std::chrono::nanoseconds(kHandoverNs) + 100ms);  // stimulus: the silence
  ASSERT_TRUE(rogue->publish(reference(2000, 99)));
  EXPECT_EQ(drained_anchors(inbox), std::vector<std::uint32_t>{99u});
  EXPECT_EQ(inbox.writer_sessions(), 2u);
  // Now the old writer is the foreign one.
  ASSERT_TRUE(legit->publish(reference(51, 7)));
  EXPECT_TRUE(drained_anchors(inbox).empty());
  EXPECT_EQ(inbox.rejected(safety::Verdict::kForeignWriter), 51u);
  EXPECT_EQ(inbox.counts().accepted(), 51u);
}

}  // namespace
}  // namespace teleop::runtime
