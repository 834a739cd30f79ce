// teleop-config-reference: prints docs/config.md, the reference of every config key, from the
// parameter lists the loaders read (config/fields.hpp). A test fails when the page is stale.

#include <iostream>

#include "devices/registry.hpp"
#include "station_fields.hpp"
#include "vehicle_fields.hpp"

namespace {

using namespace teleop;

template <class S>
std::vector<config::FieldDoc> keys_of() {
  S s{};
  return config::document("", [&](auto& v) { service::fields(v, s); });
}

std::vector<config::FieldDoc> dds_keys() {
  transport::ParticipantConfig p;
  auto rows = config::document("dds.", [&](auto& v) { config::fields(v, p); });
  service::StreamQos q;
  service::for_each_stream(q, [&](const char* name, transport::Qos& qos) {
    rows.push_back({std::string("dds.qos.") + name, "section", "", "", "", "QoS of this stream (defaults shown)"});
    for (auto& r : config::document(std::string("dds.qos.") + name + ".", [&](auto& v) { config::fields(v, qos); }))
      rows.push_back(r);
  });
  return rows;
}

}  // namespace

int main() {
  std::cout << "# Config keys\n\n"
               "Every key the services read, with its type, default, unit and rule. Generated from the\n"
               "parameter lists the loaders use (`common/config/fields.hpp`): do not edit by hand, run\n"
               "`build/services/node/teleop-config-reference > docs/config.md` (the test `config_reference`\n"
               "fails when this page is stale). Loading is strict: an unknown key is an error naming the key\n"
               "and the file; a value that breaks its rule is an error naming the key, the value and the rule\n"
               "(exit code 2). Vectors are lists of numbers, `6 numbers` = [x y z linear; x y z angular].\n\n";
  std::cout << "## Station (`deploy/config/station*.yaml`)\n\n" << config::markdown_table(keys_of<service::StationConfig>());
  std::cout << "\n### `haptic`: the station's device\n\n" << config::markdown_table(devices::haptic_keys());
  std::cout << "\n## Vehicle (`deploy/config/vehicle*.yaml`)\n\n" << config::markdown_table(keys_of<service::VehicleConfig>());
  std::cout << "\n### `platform`: the vehicle's device\n\n" << config::markdown_table(devices::platform_keys());
  std::cout << "\n## `dds`: both services (`common/config/dds_config.hpp`)\n\n" << config::markdown_table(dds_keys());
  return 0;
}
