#pragma once
// What a service says about its DDS participant. Plain data, loaded from the `dds:` section
// of a service config (common/config) or filled in by tests.

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "transport/participant_slots.hpp"

namespace teleop::transport {

enum class Vendor { kFastDds, kCycloneDds, kInProc };

// "fastdds" | "cyclonedds" | "inproc"
inline std::string to_string(Vendor v) {
  switch (v) {
    case Vendor::kFastDds: return "fastdds";
    case Vendor::kCycloneDds: return "cyclonedds";
    case Vendor::kInProc: return "inproc";
  }
  return "unknown";
}

// Throws std::invalid_argument naming the accepted values.
inline Vendor vendor_from_string(const std::string& s) {
  if (s == "fastdds") return Vendor::kFastDds;
  if (s == "cyclonedds") return Vendor::kCycloneDds;
  if (s == "inproc") return Vendor::kInProc;
  throw std::invalid_argument("unknown DDS vendor '" + s +
                              "' (expected fastdds | cyclonedds | inproc)");
}

// DDS Security (OMG DDS-Security 1.1 builtin plugins: PKI-DH authentication, Access-Permissions,
// AES-GCM-GMAC crypto). Plain file paths; the backends turn them into "file:" URIs. The
// documents are made by deploy/security/make_security.sh. Off = a plain, open participant.
struct SecurityConfig {
  bool enabled = false;
  std::string identity_ca;           // CA certificate that signed every peer's identity (PEM)
  std::string identity_certificate;  // this participant's certificate (PEM), signed by it
  std::string private_key;           // this participant's private key (PEM, unencrypted)
  std::string permissions_ca;        // CA certificate that signed governance and permissions
  std::string governance;            // signed governance document (S/MIME, .p7s)
  std::string permissions;           // signed permissions document of this identity (.p7s)
  // A discovered peer still not authenticated this long after discovery is reported
  // (Participant::peer_authentication). A handshake on one LAN takes well under 1 s; Fast DDS
  // resends an unanswered request after 0.5 s, 1 s, 2 s..., so 3 s covers two lost requests.
  std::chrono::milliseconds authentication_timeout{3000};
};

struct ParticipantConfig {
  Vendor vendor = Vendor::kFastDds;
  std::uint32_t domain_id = 0;         // 0..232 (RTPS port mapping)
  std::string name = "teleop";         // participant name, shown by DDS tools

  // Restrict to 127.0.0.1 with unicast discovery to `peers` (or 127.0.0.1 itself). This is
  // the test profile: with a dedicated domain id per test, parallel runs never cross.
  bool loopback_only = false;
  // Unicast discovery peers (addresses). Empty = the vendor's multicast discovery.
  std::vector<std::string> peers;
  // Network interfaces to use (addresses or names). Empty = the vendor's default.
  std::vector<std::string> interfaces;
  // Station/vehicle pairs this host runs on this domain: sizes the participant slots every
  // service searches for peers (participant_slots.hpp). The same on every service of a domain.
  std::uint32_t max_pairs = kDefaultMaxPairs;

  // Vendor XML passthrough. Fast DDS: an XML profiles file and the participant profile name
  // in it to use. Cyclone: a <CycloneDDS> XML string, or "file://..." URI(s), appended after
  // the settings above so it can override them.
  std::string fastdds_profiles_file;
  std::string fastdds_participant_profile;
  std::string cyclonedds_config;

  // Fast DDS only: shared memory transport and intra-process delivery. Off in the loopback
  // profile so the wire (and any loss injected on it) is really used.
  bool shared_memory = false;

  // Network-level loss injected by the vendor's own test hooks (Fast DDS
  // test_UDPv4TransportDescriptor; Cyclone Internal/Test/XmitLossiness). 0 = off.
  double wire_drop_probability = 0.0;

  SecurityConfig security;
};

// Unicast discovery (loopback_only or peers): peers are looked for at fixed ports, within the
// participant slots of dds.max_pairs (participant_slots.hpp).
inline bool unicast_discovery(const ParticipantConfig& c) { return c.loopback_only || !c.peers.empty(); }

// The in-process transport on `domain` (unit tests, benchmarks): no sockets, no discovery.
inline ParticipantConfig inproc_config(std::uint32_t domain) {
  ParticipantConfig c;
  c.vendor = Vendor::kInProc;
  c.domain_id = domain;
  return c;
}

}  // namespace teleop::transport
