// The `dds.security:` config section and what the backends make of it: strict loading (a
// missing file or key is named), the Cyclone <Security> XML, and a service refusing to start
// with a missing document. Uses credentials made at run time by make_security.sh.
#include <gtest/gtest.h>

#include <filesystem>

#include "config/dds_config.hpp"
#include "harness.hpp"
#include "security_support.hpp"
#include "transport/cyclonedds/cyclonedds_xml.hpp"

namespace teleop::security_test {
namespace {

using namespace std::chrono_literals;

std::string dds_yaml(const std::string& vendor, const std::string& security) {
  return "dds:\n  vendor: " + vendor + "\n  domain_id: 40\n" + security;
}

std::string error_of(const std::string& yaml) {
  try {
    const auto m = config::Map::from_string(yaml, "vehicle.yaml");
    config::load_participant(m.child("dds"));
    m.finish();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SecurityConfig, LoadsEveryPathOfTheGeneratedSection) {
  const auto& cred = credentials();
  const auto m = config::Map::from_string(
      dds_yaml("fastdds", security_section(cred.trusted_dir, "vehicle-1")), "vehicle.yaml");
  const auto c = config::load_participant(m.child("dds"));
  m.finish();
  EXPECT_TRUE(c.security.enabled);
  EXPECT_EQ(c.security.identity_ca, cred.trusted_dir + "/identity_ca.pem");
  EXPECT_EQ(c.security.identity_certificate, cred.trusted_dir + "/vehicle-1/cert.pem");
  EXPECT_EQ(c.security.private_key, cred.trusted_dir + "/vehicle-1/key.pem");
  EXPECT_EQ(c.security.permissions_ca, cred.trusted_dir + "/permissions_ca.pem");
  EXPECT_EQ(c.security.governance, cred.trusted_dir + "/governance.p7s");
  EXPECT_EQ(c.security.permissions, cred.trusted_dir + "/vehicle-1/permissions.p7s");
}

TEST(SecurityConfig, AbsentOrDisabledMeansOpen) {
  const auto m = config::Map::from_string(dds_yaml("fastdds", ""), "v.yaml");
  EXPECT_FALSE(config::load_participant(m.child("dds")).security.enabled);
  // Disabled: the paths are not checked (they may point at files not deployed yet).
  EXPECT_EQ(error_of(dds_yaml("fastdds", "  security: {enabled: false, governance: /nonexistent.p7s}\n")), "");
}

TEST(SecurityConfig, ErrorsNameTheKeyAndTheFile) {
  const auto& cred = credentials();
  std::string section = security_section(cred.trusted_dir, "station-1");
  const std::string perm = cred.trusted_dir + "/station-1/permissions.p7s";
  const std::string missing = cred.work_dir + "/no-such-permissions.p7s";
  EXPECT_EQ(error_of(dds_yaml("fastdds", integration::replace_once(section, perm, missing))),
            "vehicle.yaml: 'dds.security.permissions' = '" + missing + "' must be a readable file");
  // A folder is not a document.
  EXPECT_EQ(error_of(dds_yaml("fastdds", integration::replace_once(section, perm, cred.trusted_dir))),
            "vehicle.yaml: 'dds.security.permissions' = '" + cred.trusted_dir +
                "' must be a readable file");
  const std::string gov_line = "    governance: " + cred.trusted_dir + "/governance.p7s\n";
  EXPECT_EQ(error_of(dds_yaml("fastdds", integration::replace_once(section, gov_line, ""))),
            "vehicle.yaml: missing required key 'dds.security.governance'");
  EXPECT_EQ(error_of(dds_yaml("fastdds", section + "    password: x\n")),
            "vehicle.yaml: unknown key 'dds.security.password'");
  EXPECT_EQ(error_of(dds_yaml("inproc", section)),
            "vehicle.yaml: 'dds.security.enabled' = true needs vendor fastdds or cyclonedds "
            "(inproc has no DDS Security)");
}

TEST(SecurityConfig, AuthenticationTimeoutDefaultsTo3sAndMustBePositive) {
  const auto& cred = credentials();
  const std::string section = security_section(cred.trusted_dir, "station-1");
  auto load = [](const std::string& yaml) {
    const auto m = config::Map::from_string(yaml, "station.yaml");
    const auto c = config::load_participant(m.child("dds"));
    m.finish();
    return c.security.authentication_timeout;
  };
  EXPECT_EQ(load(dds_yaml("fastdds", section)), 3000ms);
  EXPECT_EQ(load(dds_yaml("fastdds", section + "    authentication_timeout_ms: 1500\n")), 1500ms);
  EXPECT_EQ(error_of(dds_yaml("fastdds", section + "    authentication_timeout_ms: 0\n")),
            "vehicle.yaml: 'dds.security.authentication_timeout_ms' = 0 must be >= 1");
}

TEST(CycloneSecurityXml, SectionNamesPluginsAndAbsoluteDocuments) {
  const auto& cred = credentials();
  transport::ParticipantConfig c;
  c.vendor = transport::Vendor::kCycloneDds;
  c.loopback_only = true;
  EXPECT_EQ(transport::cyclonedds::domain_config(c).find("<Security>"), std::string::npos);

  c.security.enabled = true;
  c.security.identity_ca = cred.trusted_dir + "/identity_ca.pem";
  c.security.identity_certificate = cred.trusted_dir + "/vehicle-1/cert.pem";
  c.security.private_key = cred.trusted_dir + "/vehicle-1/key.pem";
  c.security.permissions_ca = cred.trusted_dir + "/permissions_ca.pem";
  c.security.governance = cred.trusted_dir + "/governance.p7s";
  c.security.permissions = cred.trusted_dir + "/vehicle-1/permissions.p7s";
  const std::string xml = transport::cyclonedds::domain_config(c);
  EXPECT_NE(xml.find("<IdentityCA>file:" + c.security.identity_ca + "</IdentityCA>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<Permissions>file:" + c.security.permissions + "</Permissions>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("initFunction=\"init_crypto\""), std::string::npos) << xml;
  // Debian keeps the plugins outside the library path: each must resolve to a real file.
  for (const char* plugin : {"dds_security_auth", "dds_security_ac", "dds_security_crypto"}) {
    const std::string path = transport::cyclonedds::security_plugin_path(plugin);
    EXPECT_TRUE(std::filesystem::is_regular_file(path)) << plugin << " -> " << path;
    EXPECT_NE(xml.find("<Library path=\"" + path + "\""), std::string::npos) << xml;
  }

  c.security.governance = "/tmp/a,b.p7s";
  try {
    transport::cyclonedds::domain_config(c);
    ADD_FAILURE() << "a comma in a path must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "dds: 'security.governance' = '/tmp/a,b.p7s': character ',' at offset 6 is not "
                 "allowed in a security file path");
  }
}

TEST(SecureServiceConfig, VehicleWithAMissingDocumentExitsNamingIt) {
  const auto& cred = credentials();
  const std::string missing = cred.work_dir + "/gone/key.pem";
  const std::string section = integration::replace_once(
      security_section(cred.trusted_dir, "vehicle-1"), cred.trusted_dir + "/vehicle-1/key.pem", missing);
  const std::string path = cred.work_dir + "/vehicle_missing_key.yaml";
  integration::write_text(path, service_config_with("vehicle", section));
  integration::ServiceRun run;
  run.vendor = "fastdds";
  run.domain = 40;
  run.config = path;
  run.duration_s = 1;
  run.output = cred.work_dir + "/vehicle_missing_key.out";
  auto p = integration::start(integration::Service::kVehicle, run);
  EXPECT_EQ(p->wait(20s), 2) << p->output();
  EXPECT_NE(p->output().find("'dds.security.private_key' = '" + missing + "' must be a readable file"),
            std::string::npos)
      << p->output();
}

}  // namespace
}  // namespace teleop::security_test
