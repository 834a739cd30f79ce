#include "config/dds_config.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>

namespace teleop::config {
namespace {

using std::chrono::duration_cast;
using std::chrono::milliseconds;
using transport::Nanos;

// 1000 h: far beyond any sensible QoS duration, far below what int64 nanoseconds hold.
constexpr double kMaxMs = 3.6e9;

Nanos from_ms(double ms) {
  return duration_cast<Nanos>(std::chrono::duration<double, std::milli>(ms));
}

double duration_ms(const Map& m, const std::string& key, double def) {
  const double ms = non_negative(m, key, m.get<double>(key, def));
  m.check(key, ms <= kMaxMs, ms, "must be <= 3.6e+09 (1000 h)");
  return ms;
}
double to_ms(Nanos d) { return std::chrono::duration<double, std::milli>(d).count(); }

std::optional<Nanos> optional_duration(const Map& m, const std::string& key,
                                       const std::optional<Nanos>& def) {
  const double ms = duration_ms(m, key, def ? to_ms(*def) : 0.0);
  if (ms == 0.0) return std::nullopt;
  return from_ms(ms);
}

// A security document must exist when the service starts, not when discovery first needs it
// (the vendors report a missing file as a bare "participant creation failed").
std::string security_file(const Map& m, const std::string& key) {
  const auto path = m.required<std::string>(key);
  m.check(key, !path.empty(), path, "must name a file");
  std::error_code ec;
  m.check(key, std::filesystem::is_regular_file(path, ec) && std::ifstream(path).good(), path,
          "is not a readable file");
  return path;
}

transport::SecurityConfig load_security(const Map& m, transport::Vendor vendor) {
  transport::SecurityConfig s;
  s.enabled = m.get<bool>("enabled", false);
  if (!s.enabled) {
    // Present but off: the paths may still be there (to toggle one key); mark them read.
    for (const char* key : {"identity_ca", "identity_certificate", "private_key", "permissions_ca",
                            "governance", "permissions"})
      m.get<std::string>(key, "");
    m.get<double>("authentication_timeout_ms", 0.0);
    return s;
  }
  if (vendor == transport::Vendor::kInProc)
    m.fail("enabled", "true", "needs vendor fastdds or cyclonedds (inproc has no DDS Security)");
  s.identity_ca = security_file(m, "identity_ca");
  s.identity_certificate = security_file(m, "identity_certificate");
  s.private_key = security_file(m, "private_key");
  s.permissions_ca = security_file(m, "permissions_ca");
  s.governance = security_file(m, "governance");
  s.permissions = security_file(m, "permissions");
  const double timeout_ms = duration_ms(m, "authentication_timeout_ms",
                                        static_cast<double>(s.authentication_timeout.count()));
  m.check("authentication_timeout_ms", timeout_ms >= 1.0, timeout_ms, "must be >= 1");
  s.authentication_timeout = std::chrono::milliseconds(static_cast<std::int64_t>(timeout_ms));
  return s;
}

}  // namespace

transport::Qos load_qos(const Map& m, const transport::Qos& d) {
  using namespace transport;
  Qos q = d;
  const auto rel = one_of(m, "reliability", m.get<std::string>("reliability", to_string(d.reliability)),
                          {"best_effort", "reliable"});
  q.reliability = rel == "reliable" ? Reliability::kReliable : Reliability::kBestEffort;
  q.max_blocking_time = from_ms(duration_ms(m, "max_blocking_ms", to_ms(d.max_blocking_time)));
  const auto dur = one_of(m, "durability", m.get<std::string>("durability", to_string(d.durability)),
                          {"volatile", "transient_local"});
  q.durability = dur == "transient_local" ? Durability::kTransientLocal : Durability::kVolatile;
  const auto hist = one_of(m, "history", m.get<std::string>("history", to_string(d.history)),
                           {"keep_last", "keep_all"});
  q.history = hist == "keep_all" ? HistoryKind::kKeepAll : HistoryKind::kKeepLast;
  q.depth = m.get<int>("depth", d.depth);
  m.check("depth", q.depth >= 1 && q.depth <= 10000, q.depth, "must be in [1, 10000]");
  q.deadline = optional_duration(m, "deadline_ms", d.deadline);
  q.lifespan = optional_duration(m, "lifespan_ms", d.lifespan);
  const auto live = one_of(m, "liveliness", m.get<std::string>("liveliness", to_string(d.liveliness)),
                           {"automatic", "manual_by_participant", "manual_by_topic"});
  q.liveliness = live == "automatic"               ? LivelinessKind::kAutomatic
                 : live == "manual_by_participant" ? LivelinessKind::kManualByParticipant
                                                   : LivelinessKind::kManualByTopic;
  q.liveliness_lease = optional_duration(m, "liveliness_lease_ms", d.liveliness_lease);
  q.heartbeat_period = from_ms(positive(m, "heartbeat_ms", duration_ms(m, "heartbeat_ms", to_ms(d.heartbeat_period))));
  return q;
}

transport::ParticipantConfig load_participant(const Map& m, std::optional<std::uint32_t> domain) {
  transport::ParticipantConfig c;
  const auto vendor =
      one_of(m, "vendor", m.required<std::string>("vendor"), {"fastdds", "cyclonedds", "inproc"});
  c.vendor = transport::vendor_from_string(vendor);
  c.domain_id = m.required<std::uint32_t>("domain_id");
  m.check("domain_id", c.domain_id <= 232, c.domain_id, "must be <= 232");
  if (domain) {
    if (*domain > 232) throw ConfigError("--domain " + std::to_string(*domain) + " must be <= 232");
    c.domain_id = *domain;
  }
  c.name = m.get<std::string>("participant_name", c.name);
  c.loopback_only = m.get<bool>("loopback_only", c.loopback_only);
  c.peers = m.get<std::vector<std::string>>("peers", {});
  c.interfaces = m.get<std::vector<std::string>>("interfaces", {});
  c.max_pairs = positive(m, "max_pairs", m.get<std::uint32_t>("max_pairs", c.max_pairs));
  const std::uint64_t slots = 2ULL * c.max_pairs + transport::kToolParticipants;  // no wrap-around
  const std::uint32_t limit = transport::participant_slot_limit(c.domain_id);
  m.check("max_pairs", slots <= limit, c.max_pairs,
          "needs " + std::to_string(slots) + " participant slots (2 per pair + " +
              std::to_string(transport::kToolParticipants) + "); domain " + std::to_string(c.domain_id) +
              (domain ? " (--domain)" : "") +
              " has " + std::to_string(limit) + " on one host (RTPS port mapping), so at most " +
              std::to_string((limit - transport::kToolParticipants) / 2) + " pairs");
  c.fastdds_profiles_file = m.get<std::string>("fastdds_profiles_file", "");
  c.fastdds_participant_profile = m.get<std::string>("fastdds_participant_profile", "");
  c.cyclonedds_config = m.get<std::string>("cyclonedds_config", "");
  c.shared_memory = m.get<bool>("shared_memory", false);
  c.wire_drop_probability =
      in_range(m, "wire_drop_probability", m.get<double>("wire_drop_probability", 0.0), 0.0, 1.0);
  if (const auto sec = m.optional_child("security")) c.security = load_security(*sec, c.vendor);
  return c;
}

}  // namespace teleop::config
