#pragma once
// The `dds:` section shared by every service config, and QoS blocks.
//
//   dds:
//     vendor: fastdds            # fastdds | cyclonedds | inproc  (required)
//     domain_id: 0               # 0..232 (required)
//     participant_name: station
//     loopback_only: false
//     peers: [192.168.1.20]      # unicast discovery peers
//     interfaces: []
//     max_pairs: 10              # station/vehicle pairs on this host and domain: sizes the
//                                # participant slots (2 per pair + 4) searched for peers with
//                                # unicast discovery; the same on every service of the domain
//     fastdds_profiles_file: ""  # vendor XML passthrough
//     fastdds_participant_profile: ""
//     cyclonedds_config: ""      # <CycloneDDS> XML text or file:// URI
//     shared_memory: false
//     wire_drop_probability: 0   # vendor test hook, 0..1
//     security:                  # DDS Security; deploy/security/make_security.sh makes these
//       enabled: false           # true: every path below is required and must be readable
//       identity_ca: /etc/teleop/security/identity_ca.pem      # paths as given (relative:
//       identity_certificate: /etc/teleop/security/station-1/cert.pem   # to the cwd)
//       private_key: /etc/teleop/security/station-1/key.pem
//       permissions_ca: /etc/teleop/security/permissions_ca.pem
//       governance: /etc/teleop/security/governance.p7s
//       permissions: /etc/teleop/security/station-1/permissions.p7s
//       authentication_timeout_ms: 3000  # a discovered peer not authenticated by then is
//                                        # reported (warning + Participant::peer_authentication)
//     qos:                       # per stream, every policy optional
//       reference: {reliability: best_effort, depth: 1, deadline_ms: 5}
//
// QoS keys: reliability (best_effort|reliable), max_blocking_ms, durability
// (volatile|transient_local), history (keep_last|keep_all), depth, deadline_ms,
// lifespan_ms, liveliness (automatic|manual_by_participant|manual_by_topic),
// liveliness_lease_ms, heartbeat_ms. A duration of 0 means infinite.

#include <cstdint>
#include <optional>

#include "config/yaml_map.hpp"
#include "transport/participant_config.hpp"
#include "transport/qos.hpp"

namespace teleop::config {

// `domain` (a command line's --domain, 0..232) replaces `domain_id` before the rules that
// depend on the domain (the participant slots of `max_pairs`) are checked.
transport::ParticipantConfig load_participant(const Map& dds, std::optional<std::uint32_t> domain = std::nullopt);
transport::Qos load_qos(const Map& qos, const transport::Qos& defaults);

}  // namespace teleop::config
