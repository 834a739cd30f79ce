#pragma once
// Builds the Cyclone DDS domain configuration of one participant from the neutral
// ParticipantConfig. Vendor-neutral header (plain strings), so tests can check the XML
// without any Cyclone type; only this folder uses it.
//
// What is configured and why:
//   * loopback_only: NetworkInterface 127.0.0.1, AllowMulticast=false, unicast peers
//     (127.0.0.1 or config.peers). `lo` has no MULTICAST flag on these machines, so
//     multicast discovery cannot be relied upon there.
//   * peers (any mode): unicast discovery, AllowMulticast=false. With unicast discovery
//     Cyclone needs well-known ports: ParticipantIndex=auto, MaxAutoParticipantIndex
//     participant_slots(max_pairs) (transport/participant_slots.hpp): Cyclone 0.10 picks an
//     index below it (measured: with indexes 0..22 taken and the maximum 23 it fails), so the
//     indexes are 0..slots-1, the same as Fast DDS's initial-peers range; both vendors use
//     the standard RTPS port mapping, so a Fast DDS participant with loopback initial peers
//     finds us and we find it.
//   * LeaseDuration 10 s: our own watchdogs do safety, the lease only cleans up.
//   * Internal/HeartbeatInterval: Cyclone has no per-writer heartbeat setting, so the
//     reliable heartbeat period is a domain setting (kDomainHeartbeatMs).
//   * SharedMemory disabled explicitly: iceoryx silently turns off with a deadline QoS, so
//     it must not be half-used.
//   * wire_drop_probability -> Internal/Test/XmitLossiness (see xmit_lossiness_permille).
//   * security.enabled: a <Security> section with the builtin Authentication (PKI-DH),
//     AccessControl and Cryptographic plugins and absolute file: URIs of the documents.
//     Debian installs the plugins outside the library path (libddsc0debian/), so each
//     <Library> names its file (security_plugin_path).
//   * config.cyclonedds_config is appended after ours (comma-separated list, later entries
//     override earlier ones), so users can override any of the above.

#include <string>

#include "transport/participant_config.hpp"

namespace teleop::transport::cyclonedds {

inline constexpr int kLeaseDurationS = 10;
inline constexpr int kDomainHeartbeatMs = 20;

// Cyclone 0.10's Internal/Test/XmitLossiness is an integer count per thousand of outgoing
// UDP packets (RTPS messages, discovery and heartbeats included) dropped by the sender:
// a packet is dropped when random() % 1000 < value. So probability p maps to round(1000 p);
// a non-zero p below 0.0005 maps to 1 (0.1 %) rather than silently to "off".
// Throws std::invalid_argument unless 0 <= p <= 1.
int xmit_lossiness_permille(double probability);

// Where the Cyclone security plugin `plugin` ("dds_security_auth", "dds_security_ac",
// "dds_security_crypto") is: next to the loaded libddsc or in its Debian subfolder
// libddsc0debian/; else `plugin` itself, left to Cyclone's default lookup.
std::string security_plugin_path(const std::string& plugin);

// The configuration string passed to dds_create_domain(). Throws std::invalid_argument
// naming the offending field and value (e.g. a peer address with XML metacharacters).
std::string domain_config(const ParticipantConfig& config);

}  // namespace teleop::transport::cyclonedds
