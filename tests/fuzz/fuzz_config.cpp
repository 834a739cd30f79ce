// Fuzz target: the strict YAML config loader (config/yaml_map.hpp) and the dds section
// (config/dds_config.hpp), as a service loads them: Map::from_string, the dds child through
// load_participant, its qos streams through load_qos, then finish().
//
// Input: YAML text. Oracle besides the sanitizers: yaml_map.hpp's contract that every
// problem is a ConfigError whose message starts with the display name; any other exception
// (a yaml-cpp type escaping, std::out_of_range, ...) is a finding. A loaded dds section must
// also satisfy the rules load_participant/load_qos enforce.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <typeinfo>

#include "config/dds_config.hpp"
#include "config/yaml_map.hpp"
#include "fuzz_support.hpp"
#include "transport/qos.hpp"

namespace teleop::fuzz {
namespace {

const std::string kName = "fuzz.yaml";

void check_qos(const transport::Qos& q) {
  if (q.depth < 1 || q.depth > 10000) finding("load_qos accepted depth %d", q.depth);
  if (q.heartbeat_period.count() <= 0) finding("load_qos accepted a non-positive heartbeat");
  if (q.max_blocking_time.count() < 0) finding("load_qos accepted a negative max_blocking_ms");
}

void load(const std::string& text) {
  const config::Map root = config::Map::from_string(text, kName);
  // The root's finish() is tried last and separately: a service config has other sections
  // this target does not read, so an 'unknown key' there is expected.
  try {
    if (root.has("dds")) {
      const config::Map dds = root.child("dds");
      const transport::ParticipantConfig p = config::load_participant(dds);
      if (p.domain_id > 232) finding("load_participant accepted domain_id %u", p.domain_id);
      if (!(p.wire_drop_probability >= 0.0 && p.wire_drop_probability <= 1.0))
        finding("load_participant accepted wire_drop_probability %g", p.wire_drop_probability);
      if (const auto qos = dds.optional_child("qos")) {
        const transport::Qos defaults[] = {transport::high_rate_qos(), transport::high_rate_qos(),
                                           transport::state_qos()};
        const char* streams[] = {"reference", "feedback", "state"};
        for (int i = 0; i < 3; ++i) {
          if (const auto s = qos->optional_child(streams[i])) check_qos(config::load_qos(*s, defaults[i]));
        }
      }
      dds.finish();
    }
    // A few other shapes the services read, so lists, vectors and nested children get fed.
    if (const auto rc = root.optional_child("rate_control")) {
      (void)rc->get_vector("v_ref_limit", {1.0, 1.0, 1.0});
      (void)config::positive(*rc, "v_max", rc->get<double>("v_max", 1.0));
    }
    if (const auto fb = root.optional_child("feedback")) {
      const auto k = fb->get_vector("K_rec", {50, 50, 50, 2, 2, 2});
      if (k.size() != 6) finding("get_vector returned %zu numbers, not 6", k.size());
      for (double v : k)
        if (!std::isfinite(v)) finding("get_vector returned a non-finite number");
      (void)fb->get<bool>("recentering", true);
      (void)fb->get<std::int64_t>("seed", 0);
      (void)fb->get<std::uint64_t>("count", 0);
    }
    for (const config::Map& item : root.optional_list("segments")) {
      (void)item.get<std::string>("name", "");
      (void)item.get<std::vector<std::string>>("tags", {});
    }
  } catch (const config::ConfigError& e) {
    if (!starts_with(e.what(), kName + ":")) finding("ConfigError without the file name: '%s'", e.what());
  }
  root.finish();
}

}  // namespace
}  // namespace teleop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleop;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    fuzz::load(text);
  } catch (const config::ConfigError& e) {
    if (!fuzz::starts_with(e.what(), fuzz::kName + ":"))
      fuzz::finding("ConfigError without the file name: '%s'", e.what());
  } catch (const std::exception& e) {
    fuzz::finding("the config loader threw %s, not ConfigError: '%s'", typeid(e).name(), e.what());
  } catch (...) {
    fuzz::finding("the config loader threw a non-std exception");
  }
  return 0;
}
