// take() and publish() on the hot path: heap allocations counted on the calling thread after
// warm-up. Neither may allocate: take() uses a preallocated generated sample and SampleInfo,
// publish() a preallocated generated sample, and Fast DDS 2.9.1's synchronous best-effort
// send path was measured allocation-free too (this test notices if an upgrade changes it).

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <new>

#include "transport_test_support.hpp"

namespace {
thread_local long t_allocations = 0;
}  // namespace

void* operator new(std::size_t n) {
  ++t_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++t_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace teleop::transport {
namespace {

ParticipantConfig loopback_config(const std::string& name) {
  return test::loopback_config(Vendor::kFastDds, TEST_DOMAIN_ID, name);
}

TEST(FastDdsAllocations, PublishAndTakeDoNotAllocateAfterWarmUp) {
  const long at_start = t_allocations;
  auto tx = make_participant(loopback_config("alloc_tx"));
  auto rx = make_participant(loopback_config("alloc_rx"));
  Qos q = high_rate_qos();
  q.deadline.reset();
  auto sub = rx->create_subscriber<msgs::Reference>("test/alloc/reference", q);
  auto pub = tx->create_publisher<msgs::Reference>("test/alloc/reference", q);
  ASSERT_EQ(test::wait_matched(*pub, *sub), "");
  ASSERT_GT(t_allocations, at_start) << "the counting operator new is not in use";

  msgs::Reference out, in;
  SampleInfo info;
  long take_allocations = 0, publish_allocations = 0;
  int taken = 0;
  for (int i = 0; i < 400; ++i) {
    out.header.sequence_number = static_cast<std::uint64_t>(i + 1);
    const bool measuring = i >= 100;
    long before = t_allocations;
    pub->publish(out);
    if (measuring) publish_allocations += t_allocations - before;
    if (!sub->wait(std::chrono::milliseconds(50))) continue;
    before = t_allocations;
    while (sub->take(in, &info)) taken += measuring;
    if (measuring) take_allocations += t_allocations - before;
  }
  ASSERT_GT(taken, 200) << "too few samples to say anything";
  EXPECT_EQ(take_allocations, 0) << "take() allocated over " << taken << " samples";
  EXPECT_EQ(publish_allocations, 0) << "publish() allocated over 300 samples";
  std::printf("publish(): %ld allocations over 300 samples; take(): %ld over %d\n",
              publish_allocations, take_allocations, taken);
}

}  // namespace
}  // namespace teleop::transport
