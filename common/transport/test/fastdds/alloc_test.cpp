// take() and publish() on the hot path: heap allocations counted on the calling thread after
// warm-up. Neither may allocate: take() uses a preallocated generated sample and SampleInfo,
// publish() a preallocated generated sample, and Fast DDS 2.9.1's synchronous best-effort
// send path was measured allocation-free too (this test notices if an upgrade changes it).

#include <gtest/gtest.h>

#include <cstdio>

#include "testing/alloc_guard.hpp"
#include "transport_test_support.hpp"

namespace teleop::transport {
namespace {

ParticipantConfig loopback_config(const std::string& name) {
  return test::loopback_config(Vendor::kFastDds, TEST_DOMAIN_ID, name);
}

TEST(FastDdsAllocations, PublishAndTakeDoNotAllocateAfterWarmUp) {
  std::unique_ptr<Participant> tx, rx;
  {
    const testing::AllocationGuard setup;
    tx = make_participant(loopback_config("alloc_tx"));
    rx = make_participant(loopback_config("alloc_rx"));
    ASSERT_GT(setup.count(), 0u) << "the counting operator new is not in use";
  }
  Qos q = high_rate_qos();
  q.deadline.reset();
  auto sub = rx->create_subscriber<msgs::Reference>("test/alloc/reference", q);
  auto pub = tx->create_publisher<msgs::Reference>("test/alloc/reference", q);
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");

  msgs::Reference out, in;
  SampleInfo info;
  std::size_t take_allocations = 0, publish_allocations = 0;
  int taken = 0;
  for (int i = 0; i < 400; ++i) {
    out.header.sequence_number = static_cast<std::uint64_t>(i + 1);
    const bool measuring = i >= 100;
    {
      const testing::AllocationGuard guard;
      pub->publish(out);
      if (measuring) publish_allocations += guard.count();
    }
    if (!sub->wait(std::chrono::milliseconds(50))) continue;
    const testing::AllocationGuard guard;
    while (sub->take(in, &info)) taken += measuring;
    if (measuring) take_allocations += guard.count();
  }
  ASSERT_GT(taken, 200) << "too few samples to say anything";
  EXPECT_EQ(take_allocations, 0u) << "take() allocated over " << taken << " samples";
  EXPECT_EQ(publish_allocations, 0u) << "publish() allocated over 300 samples";
  std::printf("publish(): %zu allocations over 300 samples; take(): %zu over %d\n",
              publish_allocations, take_allocations, taken);
}

}  // namespace
}  // namespace teleop::transport
