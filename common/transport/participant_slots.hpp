#pragma once
// Participant slots of one host on one domain. Both vendors use the standard RTPS port
// mapping (PB 7400, DG 250, PG 2, d1 10, d3 11): participant index i of domain d receives
// discovery on 7400 + 250 d + 10 + 2 i and user data on 7400 + 250 d + 11 + 2 i. With unicast
// discovery (loopback_only or dds.peers) a participant looks for peers on a host only at
// the indexes 0 .. slots-1 (Cyclone MaxAutoParticipantIndex, Fast DDS maxInitialPeersRange),
// so every service of a domain must be configured with the same dds.max_pairs, and a
// participant that cannot get an index below that is never found: it is refused at start
// with a message naming the key (slots_exhausted) instead.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>

namespace teleop::transport {

// Slots per host for `max_pairs` station/vehicle pairs: 2 per pair plus kToolParticipants
// (teleop-linkcheck, a monitor, a recorder of a third party...).
inline constexpr std::uint32_t kToolParticipants = 4;
inline constexpr std::uint32_t kDefaultMaxPairs = 10;
inline std::uint32_t participant_slots(std::uint32_t max_pairs) { return 2 * max_pairs + kToolParticipants; }

inline constexpr std::uint32_t kPortBase = 7400, kDomainGain = 250, kParticipantGain = 2;
inline constexpr std::uint32_t kDiscoveryOffset = 10, kUserOffset = 11;

// The discovery (metatraffic unicast) port of index `index` on `domain`; user data: + 1.
inline std::uint32_t discovery_port(std::uint32_t domain, std::uint32_t index) {
  return kPortBase + kDomainGain * domain + kDiscoveryOffset + kParticipantGain * index;
}

// How many participant indexes domain `d` can hold on one host: both unicast ports inside
// the domain's 250-port block and <= 65535 (120 for d <= 228, 63 for d = 232).
inline std::uint32_t participant_slot_limit(std::uint32_t domain) {
  const std::uint32_t in_block = (kDomainGain - kUserOffset - 1) / kParticipantGain + 1;  // 120
  const std::uint32_t user0 = kPortBase + kDomainGain * domain + kUserOffset;
  if (user0 > 65535) return 0;
  return std::min(in_block, (65535 - user0) / kParticipantGain + 1);
}

// The lowest index below `slots` whose two unicast ports are free in this network namespace
// (probed by binding 0.0.0.0:port without SO_REUSEADDR, then closed), or nullopt. Two
// participants starting at the same instant may probe the same index: the vendors then move
// the later one to the next free index themselves.
std::optional<std::uint32_t> free_participant_index(std::uint32_t domain, std::uint32_t slots);

// The error of a participant that found every slot taken.
std::string slots_exhausted(std::uint32_t domain, std::uint32_t max_pairs);

}  // namespace teleop::transport
