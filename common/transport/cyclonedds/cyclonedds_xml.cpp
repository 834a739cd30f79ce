#include "transport/cyclonedds/cyclonedds_xml.hpp"

#include <arpa/inet.h>
#include <dlfcn.h>

#include <dds/dds.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace teleop::transport::cyclonedds {
namespace {

// Values go into attributes verbatim; rather than escaping, refuse what cannot be an
// address or interface name anyway.
void check_xml_safe(const std::string& field, const std::string& value) {
  if (value.empty()) throw std::invalid_argument("dds: '" + field + "' has an empty entry");
  const auto bad = value.find_first_of("<>&\"',");
  if (bad != std::string::npos)
    throw std::invalid_argument("dds: '" + field + "' = '" + value + "': character '" +
                                value[bad] + "' at offset " + std::to_string(bad) +
                                " is not allowed in an address or interface name");
}

// Security documents go into element text; refuse XML metacharacters (and the comma that
// separates configuration fragments) instead of escaping them.
std::string file_uri(const std::string& field, const std::string& path) {
  if (path.empty()) throw std::invalid_argument("dds: 'security." + field + "' is empty");
  const auto bad = path.find_first_of("<>&\"',");
  if (bad != std::string::npos)
    throw std::invalid_argument("dds: 'security." + field + "' = '" + path + "': character '" +
                                path[bad] + "' at offset " + std::to_string(bad) +
                                " is not allowed in a security file path");
  return "file:" + std::filesystem::absolute(path).lexically_normal().string();
}

void security_section(std::ostringstream& xml, const SecurityConfig& s) {
  const auto library = [&xml](const char* plugin, const char* init, const char* fini) {
    xml << "<Library path=\"" << security_plugin_path(plugin) << "\" initFunction=\"" << init
        << "\" finalizeFunction=\"" << fini << "\"/>";
  };
  xml << "<Security><Authentication>";
  library("dds_security_auth", "init_authentication", "finalize_authentication");
  xml << "<IdentityCertificate>" << file_uri("identity_certificate", s.identity_certificate)
      << "</IdentityCertificate><IdentityCA>" << file_uri("identity_ca", s.identity_ca)
      << "</IdentityCA><PrivateKey>" << file_uri("private_key", s.private_key)
      << "</PrivateKey></Authentication><AccessControl>";
  library("dds_security_ac", "init_access_control", "finalize_access_control");
  xml << "<PermissionsCA>" << file_uri("permissions_ca", s.permissions_ca)
      << "</PermissionsCA><Governance>" << file_uri("governance", s.governance)
      << "</Governance><Permissions>" << file_uri("permissions", s.permissions)
      << "</Permissions></AccessControl><Cryptographic>";
  library("dds_security_crypto", "init_crypto", "finalize_crypto");
  xml << "</Cryptographic></Security>";
}

bool is_ip_address(const std::string& s) {
  unsigned char buf[16];
  return inet_pton(AF_INET, s.c_str(), buf) == 1 || inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

}  // namespace

std::string security_plugin_path(const std::string& plugin) {
  const std::string file = "lib" + plugin + ".so";
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_domain), &info) != 0 && info.dli_fname) {
    const auto libdir = std::filesystem::path(info.dli_fname).parent_path();
    std::error_code ec;
    for (const auto& dir : {libdir / "libddsc0debian", libdir}) {
      const auto candidate = dir / file;
      if (std::filesystem::is_regular_file(candidate, ec)) return candidate.string();
    }
  }
  return plugin;  // Cyclone's own lookup: dlopen("lib<plugin>.so") on the library path
}

int xmit_lossiness_permille(double p) {
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument("dds: 'wire_drop_probability' = " + std::to_string(p) +
                                " must be within [0, 1]");
  if (p == 0.0) return 0;
  const long permille = std::lround(p * 1000.0);
  return permille < 1 ? 1 : static_cast<int>(permille);
}

std::string domain_config(const ParticipantConfig& config) {
  for (const auto& peer : config.peers) check_xml_safe("peers", peer);
  for (const auto& itf : config.interfaces) check_xml_safe("interfaces", itf);
  const int lossiness = xmit_lossiness_permille(config.wire_drop_probability);

  std::vector<std::string> peers = config.peers;
  if (config.loopback_only && peers.empty()) peers.push_back("127.0.0.1");
  const bool unicast_discovery = !peers.empty();

  std::ostringstream xml;
  xml << "<CycloneDDS><Domain Id=\"any\"><General>";
  if (config.loopback_only) {
    xml << "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>";
  } else if (!config.interfaces.empty()) {
    xml << "<Interfaces>";
    for (const auto& itf : config.interfaces)
      xml << "<NetworkInterface " << (is_ip_address(itf) ? "address" : "name") << "=\"" << itf
          << "\"/>";
    xml << "</Interfaces>";
  }
  if (unicast_discovery) xml << "<AllowMulticast>false</AllowMulticast>";
  xml << "</General><Discovery>";
  if (unicast_discovery) {
    xml << "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>"
        << participant_slots(config.max_pairs) << "</MaxAutoParticipantIndex><Peers>";
    for (const auto& peer : peers) xml << "<Peer address=\"" << peer << "\"/>";
    xml << "</Peers>";
  }
  xml << "<LeaseDuration>" << kLeaseDurationS << " s</LeaseDuration></Discovery>";
  xml << "<Internal><HeartbeatInterval>" << kDomainHeartbeatMs << " ms</HeartbeatInterval>";
  if (lossiness > 0) xml << "<Test><XmitLossiness>" << lossiness << "</XmitLossiness></Test>";
  xml << "</Internal><SharedMemory><Enable>false</Enable></SharedMemory>";
  if (config.security.enabled) security_section(xml, config.security);
  xml << "</Domain></CycloneDDS>";

  std::string out = xml.str();
  if (!config.cyclonedds_config.empty()) out += "," + config.cyclonedds_config;
  return out;
}

}  // namespace teleop::transport::cyclonedds
