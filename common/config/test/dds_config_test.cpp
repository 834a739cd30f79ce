#include <gtest/gtest.h>

#include "config/dds_config.hpp"

namespace teleop::config {
namespace {

using namespace std::chrono_literals;

std::string error_of(const std::string& yaml) {
  try {
    const Map m = Map::from_string(yaml, "vehicle.yaml");
    load_participant(m.child("dds"));
    if (auto q = m.child("dds").optional_child("qos")) load_qos(*q, transport::Qos{});
    m.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DdsConfig, LoadsEveryField) {
  const Map m = Map::from_string(R"(
dds:
  vendor: cyclonedds
  domain_id: 42
  participant_name: vehicle
  loopback_only: true
  peers: [10.0.0.2]
  wire_drop_probability: 0.1
  max_pairs: 16
)", "vehicle.yaml");
  const auto c = load_participant(m.child("dds"));
  m.finish();
  EXPECT_EQ(c.vendor, transport::Vendor::kCycloneDds);
  EXPECT_EQ(c.domain_id, 42u);
  EXPECT_EQ(c.name, "vehicle");
  EXPECT_TRUE(c.loopback_only);
  EXPECT_EQ(c.peers, std::vector<std::string>{"10.0.0.2"});
  EXPECT_DOUBLE_EQ(c.wire_drop_probability, 0.1);
  EXPECT_EQ(c.max_pairs, 16u);
}

TEST(DdsConfig, MaxPairsDefaultsAndFitsTheDomainsPorts) {
  const Map m = Map::from_string("dds: {vendor: cyclonedds, domain_id: 91}\n", "station.yaml");
  EXPECT_EQ(load_participant(m.child("dds")).max_pairs, transport::kDefaultMaxPairs);
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 1, max_pairs: 0}\n"),
            "vehicle.yaml: 'dds.max_pairs' = 0 must be > 0");
  // 120 indexes per domain (ports 7400 + 250 d + 10 .. + 249): 58 pairs + 4 tools.
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 91, max_pairs: 58}\n"), "");
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 91, max_pairs: 59}\n"),
            "vehicle.yaml: 'dds.max_pairs' = 59 needs 122 participant slots (2 per pair + 4); domain 91 "
            "has 120 on one host (RTPS port mapping), so at most 58 pairs");
  // Domain 232 ends at port 65535: 63 indexes.
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 232, max_pairs: 30}\n"),
            "vehicle.yaml: 'dds.max_pairs' = 30 needs 64 participant slots (2 per pair + 4); domain 232 "
            "has 63 on one host (RTPS port mapping), so at most 29 pairs");
}

TEST(DdsConfig, QosOverridesOnlyWhatIsGiven) {
  const Map m = Map::from_string(
      "qos: {reliability: reliable, deadline_ms: 0, depth: 8, heartbeat_ms: 5}\n", "v.yaml");
  const auto q = load_qos(m.child("qos"), transport::high_rate_qos());
  m.finish();
  EXPECT_EQ(q.reliability, transport::Reliability::kReliable);
  EXPECT_FALSE(q.deadline.has_value());  // 0 = infinite
  EXPECT_EQ(q.depth, 8);
  EXPECT_EQ(q.heartbeat_period, 5ms);
  EXPECT_EQ(q.durability, transport::Durability::kVolatile);
}

TEST(DdsConfig, ErrorsNameKeyValueAndRule) {
  EXPECT_EQ(error_of("dds: {vendor: opendds, domain_id: 1}\n"),
            "vehicle.yaml: 'dds.vendor' = 'opendds' must be one of fastdds | cyclonedds | inproc");
  EXPECT_EQ(error_of("dds: {vendor: fastdds}\n"),
            "vehicle.yaml: missing required key 'dds.domain_id'");
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 300}\n"),
            "vehicle.yaml: 'dds.domain_id' = 300 must be <= 232");
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 1, wire_drop_probability: 2}\n"),
            "vehicle.yaml: 'dds.wire_drop_probability' = 2 must be in [0, 1]");
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 1, qos: {depth: 0}}\n"),
            "vehicle.yaml: 'dds.qos.depth' = 0 must be in [1, 10000]");
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 1, qos: {reliability: sometimes}}\n"),
            "vehicle.yaml: 'dds.qos.reliability' = 'sometimes' must be one of best_effort | reliable");
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 1, qos: {deadline: 5}}\n"),
            "vehicle.yaml: unknown key 'dds.qos.deadline'");
  // Found by fuzzing: 1e300 ms overflowed the nanosecond conversion.
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 1, qos: {deadline_ms: 1e300}}\n"),
            "vehicle.yaml: 'dds.qos.deadline_ms' = 1e+300 must be <= 3.6e+09 (1000 h)");
  EXPECT_EQ(error_of("dds: {vendor: fastdds, domain_id: 1, qos: {heartbeat_ms: 1e300}}\n"),
            "vehicle.yaml: 'dds.qos.heartbeat_ms' = 1e+300 must be <= 3.6e+09 (1000 h)");
}

}  // namespace
}  // namespace teleop::config
