#include "link_config.hpp"

#include "common_fields.hpp"

namespace teleop::service {

const link::ImpairmentConfig& LinkConfig::for_stream(const std::string& stream) const {
  static const link::ImpairmentConfig kPerfect;
  const auto it = impair.find(stream);
  return it == impair.end() ? kPerfect : it->second;
}

LinkConfig load_link(const config::Map& root, const std::vector<std::string>& streams) {
  LinkConfig c;
  config::read(root, c, [&](auto& v, LinkConfig& l) { link_section(v, l, streams); });
  return c;
}

}  // namespace teleop::service
