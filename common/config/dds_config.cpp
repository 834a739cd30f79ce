#include "config/dds_config.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>

namespace teleop::config {
bool is_readable_file(const std::string& path) {
  std::error_code ec;
  return !path.empty() && std::filesystem::is_regular_file(path, ec) && std::ifstream(path).good();
}

transport::Qos load_qos(const Map& m, const transport::Qos& d) {
  transport::Qos q = d;
  read(m, q, [](auto& v, transport::Qos& x) { fields(v, x); });
  return q;
}

transport::ParticipantConfig load_participant(const Map& m, std::optional<std::uint32_t> domain) {
  transport::ParticipantConfig c;
  const FieldPaths paths = read(m, c, [](auto& v, transport::ParticipantConfig& x) { fields(v, x); });
  if (domain) {
    if (*domain > 232) throw ConfigError("--domain " + std::to_string(*domain) + " must be <= 232");
    c.domain_id = *domain;
  }
  const std::uint64_t slots = 2ULL * c.max_pairs + transport::kToolParticipants;  // no wrap-around
  const std::uint32_t limit = transport::participant_slot_limit(c.domain_id);
  if (slots > limit)
    m.fail_path(paths.at(&c.max_pairs), std::to_string(c.max_pairs),
                "needs " + std::to_string(slots) + " participant slots (2 per pair + " +
                    std::to_string(transport::kToolParticipants) + "); domain " + std::to_string(c.domain_id) +
                    (domain ? " (--domain)" : "") + " has " + std::to_string(limit) +
                    " on one host (RTPS port mapping), so at most " +
                    std::to_string((limit - transport::kToolParticipants) / 2) + " pairs");
  // Off: the paths may still be there (to toggle one key); they were read and are dropped.
  if (!c.security.enabled) c.security = transport::SecurityConfig{};
  if (c.security.enabled && c.vendor == transport::Vendor::kInProc)
    m.fail_path(paths.at(&c.security.enabled), "true", "needs vendor fastdds or cyclonedds (inproc has no DDS Security)");
  return c;
}

}  // namespace teleop::config
