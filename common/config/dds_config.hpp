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

#include "config/fields.hpp"
#include "config/yaml_map.hpp"
#include "transport/participant_config.hpp"
#include "transport/qos.hpp"

namespace teleop::config {

// `domain` (a command line's --domain, 0..232) replaces `domain_id` before the rules that
// depend on the domain (the participant slots of `max_pairs`) are checked.
// A security document must exist when the service starts, not when discovery first needs it
// (the vendors report a missing file as a bare "participant creation failed").
bool is_readable_file(const std::string& path);

// `dds.security`: DDS Security (deploy/security/make_security.sh makes the documents).
template <class V>
void fields(V& v, transport::SecurityConfig& s) {
  v("enabled", s.enabled, "", rule::any(), "true: every document below is required and must be readable");
  const Rule file = s.enabled ? rule::required() & rule::text(is_readable_file, "a readable file") : rule::any();
  v("identity_ca", s.identity_ca, "", file, "identity CA certificate (paths as given; relative: to the cwd)");
  v("identity_certificate", s.identity_certificate, "", file, "this participant's certificate");
  v("private_key", s.private_key, "", file, "this participant's private key");
  v("permissions_ca", s.permissions_ca, "", file, "permissions CA certificate");
  v("governance", s.governance, "", file, "signed governance document");
  v("permissions", s.permissions, "", file, "signed permissions document");
  v("authentication_timeout_ms", s.authentication_timeout, "ms",
    s.enabled ? detail::duration_rule() & rule::at_least(1) : rule::any(),
    "a discovered peer not authenticated by then is reported");
}

// The keys of one QoS block (`dds.qos.<stream>`).
template <class V>
void fields(V& v, transport::Qos& q) {
  using namespace transport;
  v.choice("reliability", q.reliability, {{"best_effort", Reliability::kBestEffort}, {"reliable", Reliability::kReliable}},
           "best_effort or reliable");
  v("max_blocking_ms", DurationMs{q.max_blocking_time}, "ms", rule::any(), "reliable writers: longest write block");
  v.choice("durability", q.durability, {{"volatile", Durability::kVolatile}, {"transient_local", Durability::kTransientLocal}},
           "late joiners get the last samples (transient_local)");
  v.choice("history", q.history, {{"keep_last", HistoryKind::kKeepLast}, {"keep_all", HistoryKind::kKeepAll}}, "history kind");
  v("depth", q.depth, "", rule::in(1, 10000), "keep_last depth");
  v("deadline_ms", OptionalDurationMs{q.deadline}, "ms", rule::any(), "expected sample period");
  v("lifespan_ms", OptionalDurationMs{q.lifespan}, "ms", rule::any(), "a sample older than this is dropped");
  v.choice("liveliness", q.liveliness,
           {{"automatic", LivelinessKind::kAutomatic}, {"manual_by_participant", LivelinessKind::kManualByParticipant},
            {"manual_by_topic", LivelinessKind::kManualByTopic}},
           "liveliness kind");
  v("liveliness_lease_ms", OptionalDurationMs{q.liveliness_lease}, "ms", rule::any(), "liveliness lease");
  v("heartbeat_ms", DurationMs{q.heartbeat_period}, "ms", rule::positive(), "reliable writers: heartbeat period");
}

// The participant keys of `dds` (security and qos beside them).
template <class V>
void fields(V& v, transport::ParticipantConfig& c) {
  using transport::Vendor;
  v.required_choice("vendor", c.vendor,
                    {{"fastdds", Vendor::kFastDds}, {"cyclonedds", Vendor::kCycloneDds}, {"inproc", Vendor::kInProc}},
                    "DDS implementation (the two sides may use different ones)");
  v("domain_id", c.domain_id, "", rule::required() & rule::at_most(232), "DDS domain (--domain overrides)");
  v("participant_name", c.name, "", rule::any(), "shown by DDS tools");
  v("loopback_only", c.loopback_only, "", rule::any(), "127.0.0.1 only, unicast discovery to peers");
  v("peers", c.peers, "", rule::any(), "unicast discovery peers");
  v("interfaces", c.interfaces, "", rule::any(), "network interfaces to use (empty: all)");
  v.section("security", "DDS Security (off: a plain, open participant)", [&](auto& s) { fields(s, c.security); });
  v("max_pairs", c.max_pairs, "", rule::positive(), "station/vehicle pairs on this host and domain (2 participant slots each)");
  v("fastdds_profiles_file", c.fastdds_profiles_file, "", rule::any(), "Fast DDS XML profiles file");
  v("fastdds_participant_profile", c.fastdds_participant_profile, "", rule::any(), "participant profile in it");
  v("cyclonedds_config", c.cyclonedds_config, "", rule::any(), "<CycloneDDS> XML text or file:// URI");
  v("shared_memory", c.shared_memory, "", rule::any(), "vendor shared-memory transport");
  v("wire_drop_probability", c.wire_drop_probability, "", rule::in(0.0, 1.0), "vendor test hook: drop this share on the wire");
}

transport::ParticipantConfig load_participant(const Map& dds, std::optional<std::uint32_t> domain = std::nullopt);
transport::Qos load_qos(const Map& qos, const transport::Qos& defaults);

}  // namespace teleop::config
