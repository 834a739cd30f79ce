#include "transport/participant_slots.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>

namespace teleop::transport {
namespace {

bool udp_port_free(std::uint32_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return true;  // cannot tell: let the vendor try
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

std::optional<std::uint32_t> free_participant_index(std::uint32_t domain, std::uint32_t slots) {
  const std::uint32_t n = std::min(slots, participant_slot_limit(domain));
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t port = discovery_port(domain, i);
    if (udp_port_free(port) && udp_port_free(port + 1)) return i;
  }
  return std::nullopt;
}

std::string slots_exhausted(std::uint32_t domain, std::uint32_t max_pairs) {
  const std::uint32_t slots = participant_slots(max_pairs);
  return "dds: no free participant slot on domain " + std::to_string(domain) +
         " on this host: all " + std::to_string(slots) + " that 'dds.max_pairs' = " +
         std::to_string(max_pairs) + " gives (2 per pair + " + std::to_string(kToolParticipants) +
         " for tools; UDP ports " + std::to_string(discovery_port(domain, 0)) + ".." +
         std::to_string(discovery_port(domain, slots - 1) + 1) +
         ") are in use. Raise dds.max_pairs to the pairs this host runs, in every service of the "
         "domain (a participant looks for peers only within its own slots)";
}

}  // namespace teleop::transport
