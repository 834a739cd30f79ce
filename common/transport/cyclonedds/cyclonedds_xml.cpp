#include "transport/cyclonedds/cyclonedds_xml.hpp"

#include <arpa/inet.h>

#include <cmath>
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

bool is_ip_address(const std::string& s) {
  unsigned char buf[16];
  return inet_pton(AF_INET, s.c_str(), buf) == 1 || inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

}  // namespace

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
        << kMaxAutoParticipantIndex << "</MaxAutoParticipantIndex><Peers>";
    for (const auto& peer : peers) xml << "<Peer address=\"" << peer << "\"/>";
    xml << "</Peers>";
  }
  xml << "<LeaseDuration>" << kLeaseDurationS << " s</LeaseDuration></Discovery>";
  xml << "<Internal><HeartbeatInterval>" << kDomainHeartbeatMs << " ms</HeartbeatInterval>";
  if (lossiness > 0) xml << "<Test><XmitLossiness>" << lossiness << "</XmitLossiness></Test>";
  xml << "</Internal><SharedMemory><Enable>false</Enable></SharedMemory>";
  xml << "</Domain></CycloneDDS>";

  std::string out = xml.str();
  if (!config.cyclonedds_config.empty()) out += "," + config.cyclonedds_config;
  return out;
}

}  // namespace teleop::transport::cyclonedds
