#pragma once
// Shared by the DDS Security tests: credentials made at run time by
// deploy/security/make_security.sh (never committed), and config files with a
// `dds.security:` section written into a temporary folder.

#include <string>

namespace teleop::security_test {

// Credential trees in one temporary folder per test process, each made on first use:
//   trusted_dir: CA "teleop", identities station-1/2, vehicle-1/2, observer
//   rogue_dir(): CA "rogue", the same identity names, signed by a CA nobody trusts
struct Credentials {
  std::string trusted_dir;
  std::string work_dir;  // for the tests' config files and logs
  const std::string& rogue_dir() const;
};
const Credentials& credentials();

// The `security:` section for identity `name` of `tree` (make_security.sh writes it as
// <tree>/<name>/dds_security.yaml), indented to sit under `dds:`.
std::string security_section(const std::string& tree, const std::string& name);

// deploy/config/<service>.yaml with `section` inserted into its `dds:` block.
std::string service_config_with(const std::string& service, const std::string& section);

// A config holding only a `dds:` section, for security_peer.
std::string peer_config(const std::string& vendor, unsigned domain, const std::string& name,
                        const std::string& section);

}  // namespace teleop::security_test
