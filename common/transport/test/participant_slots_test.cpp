// Participant slots (participant_slots.hpp): the port arithmetic, the probe, and both
// vendors refusing a participant with the dds.max_pairs message when every slot of the
// domain on this host is taken (instead of Cyclone's bare "Failed to find a free
// participant index", or a Fast DDS participant nobody ever discovers).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <stdexcept>
#include <vector>

#include "transport/transport.hpp"

namespace teleop::transport {
namespace {

constexpr std::uint32_t kDomain = 224;  // this test's own

// Holds UDP port `port` on 0.0.0.0 as a participant of another process would.
class HeldPort {
 public:
  explicit HeldPort(std::uint32_t port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  }
  ~HeldPort() { ::close(fd_); }
  HeldPort(const HeldPort&) = delete;
  HeldPort& operator=(const HeldPort&) = delete;
  bool bound() const { return bound_; }

 private:
  int fd_;
  bool bound_ = false;
};

ParticipantConfig loopback(Vendor v) {
  ParticipantConfig c;
  c.vendor = v;
  c.domain_id = kDomain;
  c.loopback_only = true;
  c.max_pairs = 1;  // 6 slots
  c.name = "slots";
  return c;
}

TEST(ParticipantSlots, PortMappingAndLimits) {
  EXPECT_EQ(participant_slots(1), 6u);
  EXPECT_EQ(participant_slots(16), 36u);
  EXPECT_EQ(discovery_port(0, 0), 7410u);
  EXPECT_EQ(discovery_port(91, 3), 30166u);
  EXPECT_EQ(participant_slot_limit(0), 120u);    // 7411 + 2 * 119 = 7649 < 7650
  EXPECT_EQ(participant_slot_limit(228), 120u);
  EXPECT_EQ(participant_slot_limit(232), 63u);   // 65411 + 2 * 62 = 65535
}

TEST(ParticipantSlots, ProbeSkipsTakenIndexes) {
  ASSERT_EQ(free_participant_index(kDomain, 6), 0u) << "domain " << kDomain << " busy on this host";
  HeldPort discovery0(discovery_port(kDomain, 0));
  HeldPort user1(discovery_port(kDomain, 1) + 1);  // a data port alone also takes the index
  ASSERT_TRUE(discovery0.bound() && user1.bound());
  EXPECT_EQ(free_participant_index(kDomain, 6), 2u);
  EXPECT_EQ(free_participant_index(kDomain, 2), std::nullopt);
}

class SlotsExhausted : public ::testing::TestWithParam<Vendor> {};

TEST_P(SlotsExhausted, RefusedWithTheKeyToRaise) {
  std::vector<std::unique_ptr<HeldPort>> held;
  for (std::uint32_t i = 0; i < participant_slots(1); ++i) {
    held.push_back(std::make_unique<HeldPort>(discovery_port(kDomain, i)));
    ASSERT_TRUE(held.back()->bound()) << "index " << i;
  }
  try {
    auto p = make_participant(loopback(GetParam()));
    FAIL() << "created a participant with every slot taken";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "dds: no free participant slot on domain 224 on this host: all 6 that 'dds.max_pairs' = 1 "
              "gives (2 per pair + 4 for tools; UDP ports 63410..63421) are in use. Raise dds.max_pairs to "
              "the pairs this host runs, in every service of the domain (a participant looks for peers "
              "only within its own slots)");
  }
  held.pop_back();  // one slot free again: the participant starts
  EXPECT_NO_THROW(make_participant(loopback(GetParam())));
}

INSTANTIATE_TEST_SUITE_P(Vendors, SlotsExhausted, ::testing::Values(Vendor::kFastDds, Vendor::kCycloneDds),
                         [](const auto& p) { return to_string(p.param); });

}  // namespace
}  // namespace teleop::transport
