#include "security_support.hpp"

#include <chrono>
#include <sstream>
#include <stdexcept>

#include "harness.hpp"
#include "process.hpp"

namespace teleop::security_test {
namespace {

void make_tree(const std::string& dir, const std::string& ca_name) {
  const std::string log = dir + ".log";
  testing::ChildProcess script(
      "/bin/bash",
      {testing::source_path("deploy/security/make_security.sh"), dir, "--vehicles", "1 2",
       "--ca-name", ca_name},
      log);
  const int rc = script.wait(std::chrono::seconds(60));
  if (rc != 0)
    throw std::runtime_error("make_security.sh " + dir + " exited with " + std::to_string(rc) +
                             ":\n" + script.output());
}

}  // namespace

const Credentials& credentials() {
  static const Credentials c = [] {
    Credentials x;
    x.work_dir = testing::make_temp_dir("security");
    x.trusted_dir = x.work_dir + "/trusted";
    make_tree(x.trusted_dir, "teleop");
    return x;
  }();
  return c;
}

// Only the intruder tests need it: a few seconds of openssl saved everywhere else.
const std::string& Credentials::rogue_dir() const {
  static const std::string dir = [this] {
    const std::string d = work_dir + "/rogue";
    make_tree(d, "rogue");
    return d;
  }();
  return dir;
}

std::string security_section(const std::string& tree, const std::string& name) {
  std::istringstream in(integration::read_text(tree + "/" + name + "/dds_security.yaml"));
  std::string line, out;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') out += "  " + line + "\n";
  return out;
}

std::string service_config_with(const std::string& service, const std::string& section) {
  const std::string text = integration::read_text(testing::source_path("deploy/config/" + service + ".yaml"));
  const std::string anchor = "  participant_name: " + service + "\n";
  return integration::replace_once(text, anchor, anchor + section);
}

std::string peer_config(const std::string& vendor, unsigned domain, const std::string& name,
                        const std::string& section) {
  return "dds:\n  vendor: " + vendor + "\n  domain_id: " + std::to_string(domain) +
         "\n  participant_name: " + name + "\n  loopback_only: true\n" + section;
}

}  // namespace teleop::security_test
