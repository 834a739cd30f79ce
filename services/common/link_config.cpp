#include "link_config.hpp"

#include <stdexcept>

namespace teleop::service {
namespace {

link::ImpairmentConfig load_one(const config::Map& m) {
  link::ImpairmentConfig c;
  c.enabled = m.get<bool>("enabled", c.enabled);
  c.delay_s = m.get<double>("delay_s", c.delay_s);
  if (const auto j = m.optional_child("jitter")) {
    const auto kind = config::one_of(*j, "kind", j->get<std::string>("kind", "none"),
                                     {"none", "uniform", "normal", "trace"});
    c.jitter.kind = link::jitter_kind_from_string(kind);
    c.jitter.a = j->get<double>("a", c.jitter.a);
    c.jitter.trace_file = j->get<std::string>("trace_file", "");
  }
  if (const auto l = m.optional_child("loss")) {
    const auto kind = config::one_of(*l, "kind", l->get<std::string>("kind", "none"),
                                     {"none", "bernoulli", "gilbert_elliott"});
    c.loss.kind = link::loss_kind_from_string(kind);
    c.loss.p = l->get<double>("p", c.loss.p);
    c.loss.p_good_to_bad = l->get<double>("p_good_to_bad", c.loss.p_good_to_bad);
    c.loss.p_bad_to_good = l->get<double>("p_bad_to_good", c.loss.p_bad_to_good);
    c.loss.loss_in_good = l->get<double>("loss_in_good", c.loss.loss_in_good);
    c.loss.loss_in_bad = l->get<double>("loss_in_bad", c.loss.loss_in_bad);
  }
  c.duplicate_p = m.get<double>("duplicate_p", c.duplicate_p);
  c.reorder_p = m.get<double>("reorder_p", c.reorder_p);
  c.reorder_extra_delay_s = m.get<double>("reorder_extra_delay_s", c.reorder_extra_delay_s);
  for (const config::Map& o : m.optional_list("outages"))
    c.outages.push_back({o.required<double>("start_s"), o.required<double>("duration_s")});
  c.max_in_flight = m.get<std::uint32_t>("max_in_flight", c.max_in_flight);
  c.seed = m.get<std::uint64_t>("seed", c.seed);
  return c;
}

}  // namespace

const link::ImpairmentConfig& LinkConfig::for_stream(const std::string& stream) const {
  static const link::ImpairmentConfig kPerfect;
  const auto it = impair.find(stream);
  return it == impair.end() ? kPerfect : it->second;
}

LinkConfig load_link(const config::Map& root, const std::vector<std::string>& streams) {
  LinkConfig c;
  const auto l = root.optional_child("link");
  if (!l) return c;
  c.release_priority = config::in_range(*l, "release_priority", l->get<int>("release_priority", 0), 0, 99);
  const auto impair = l->optional_child("impair");
  if (!impair) return c;
  for (const auto& stream : streams) {
    const auto s = impair->optional_child(stream);
    if (!s) continue;
    link::ImpairmentConfig cfg = load_one(*s);
    try {
      link::validate(cfg, s->path("").substr(0, s->path("").size() - 1));
    } catch (const std::invalid_argument& e) {
      throw config::ConfigError(root.display_name() + ": " + e.what());
    }
    c.impair.emplace(stream, cfg);
  }
  return c;
}

}  // namespace teleop::service
