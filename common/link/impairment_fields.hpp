#pragma once
// The parameter list of one direction's impairment (config/fields.hpp): the keys of
// `link.impair.<stream>` that both services load, docs/config.md lists and validate() names.

#include "config/fields.hpp"
#include "link/impairment_config.hpp"

namespace teleop::link {

template <class V>
void fields(V& v, Outage& o) {
  namespace rule = config::rule;
  v("start_s", o.start_s, "s", rule::required(), "from the layer's start");
  v("duration_s", o.duration_s, "s", rule::required(), "how long nothing passes");
}

template <class V>
void fields(V& v, ImpairmentConfig& c) {
  namespace rule = config::rule;
  v("enabled", c.enabled, "", rule::any(), "false: pass-through");
  v("delay_s", c.delay_s, "s", rule::any(), "fixed one-way delay");
  v.section("jitter", "added delay variation", [&](auto& j) {
    j.choice("kind", c.jitter.kind,
             {{"none", JitterKind::kNone}, {"uniform", JitterKind::kUniform}, {"normal", JitterKind::kNormal},
              {"trace", JitterKind::kTrace}},
             "distribution of the added delay");
    j("a", c.jitter.a, "s", rule::any(), "uniform: half-width; normal: standard deviation");
    j("trace_file", c.jitter.trace_file, "", rule::any(), "trace: one delay [s] per line, replayed cyclically");
  });
  v.section("loss", "dropped samples", [&](auto& l) {
    l.choice("kind", c.loss.kind,
             {{"none", LossKind::kNone}, {"bernoulli", LossKind::kBernoulli}, {"gilbert_elliott", LossKind::kGilbertElliott}},
             "loss model");
    l("p", c.loss.p, "", rule::any(), "bernoulli: drop probability per sample");
    l("p_good_to_bad", c.loss.p_good_to_bad, "", rule::any(), "gilbert_elliott: transition probability");
    l("p_bad_to_good", c.loss.p_bad_to_good, "", rule::any(), "gilbert_elliott: transition probability");
    l("loss_in_good", c.loss.loss_in_good, "", rule::any(), "gilbert_elliott: loss probability in the good state");
    l("loss_in_bad", c.loss.loss_in_bad, "", rule::any(), "gilbert_elliott: loss probability in the bad state");
  });
  v("duplicate_p", c.duplicate_p, "", rule::any(), "probability a sample is sent twice");
  v("reorder_p", c.reorder_p, "", rule::any(), "probability a sample is held back");
  v("reorder_extra_delay_s", c.reorder_extra_delay_s, "s", rule::any(), "how long a reordered sample is held back");
  v.list("outages", c.outages, "windows in which nothing passes", [](auto& o, Outage& e) { fields(o, e); });
  v("max_in_flight", c.max_in_flight, "", rule::any(), "samples held at most");
  v("seed", c.seed, "", rule::any(), "random seed");
}

}  // namespace teleop::link
