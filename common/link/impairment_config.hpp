#pragma once
// What the impairment layer does to one direction of the link (e.g. the station's outgoing
// references, or the vehicle's outgoing feedback): fixed delay, jitter, loss (Bernoulli or
// Gilbert-Elliott bursts), duplication, reordering and scheduled outages, all seeded.
//
// Plain data with default member initializers; the YAML loader (common/config) fills it and
// calls validate() right after loading, passing the key prefix it read the section from so
// errors name the key: "link.impair.loss.p = 1.5 must be in [0, 1]".
//
// All times are seconds on the clock of whoever drives the model (CLOCK_MONOTONIC for the
// decorators, virtual time for the lockstep runner). Defaults describe a perfect link.

#include <cstdint>
#include <string>
#include <vector>

namespace teleop::link {

enum class JitterKind { kNone, kUniform, kNormal, kTrace };
enum class LossKind { kNone, kBernoulli, kGilbertElliott };

struct JitterConfig {
  JitterKind kind = JitterKind::kNone;
  // uniform: half-width, delay_s + U(-a, a); normal: standard deviation, delay_s + N(0, a^2).
  // The total delay is clamped at 0, which biases the mean up when a is comparable to delay_s.
  double a = 0.0;  // [s]
  // trace: one delay [s] per line, replayed cyclically (sample k gets line k mod n) and added
  // to delay_s; set delay_s = 0 to replay a measured one-way delay trace as is. Blank lines
  // and lines starting with '#' are skipped.
  std::string trace_file;
};

struct LossConfig {
  LossKind kind = LossKind::kNone;
  double p = 0.0;  // bernoulli: drop probability per sample
  // gilbert_elliott: two-state Markov chain stepped once per sample. Each sample is dropped
  // with the loss probability of the current state, then the state transitions. With
  // loss_in_good = 0 and loss_in_bad = 1 the mean burst length is 1 / p_bad_to_good and the
  // loss rate p_good_to_bad / (p_good_to_bad + p_bad_to_good).
  double p_good_to_bad = 0.0;
  double p_bad_to_good = 1.0;
  double loss_in_good = 0.0;
  double loss_in_bad = 1.0;
};

// The link is down in [start_s, start_s + duration_s) of the schedule's clock: every sample
// offered in that window is dropped (counted as dropped_outage, not as loss; the
// Gilbert-Elliott chain is not stepped for them). The schedule starts at the event the link
// exists for, not at process start: ImpairedPublisher at the first sample offered once its
// writer has matched a reader, ImpairedSubscriber at the first sample it receives, the
// lockstep runner at virtual time 0 (its first sample). Before that the schedule's clock
// reads 0, so an outage from start_s = 0 also drops what is offered before the start.
struct Outage {
  double start_s = 0.0;     // [s] from the schedule's start
  double duration_s = 0.0;  // [s], > 0
};

struct ImpairmentConfig {
  bool enabled = false;  // false: pass-through, zero added latency, nothing drawn
  double delay_s = 0.0;  // [s] fixed one-way delay added to every sample
  JitterConfig jitter;
  LossConfig loss;
  // A duplicated sample is released twice, back to back, at the same release time.
  double duplicate_p = 0.0;
  // A reordered sample gets reorder_extra_delay_s on top of its delay, so samples offered
  // after it within that time overtake it. Jitter larger than the sample period reorders too.
  double reorder_p = 0.0;
  double reorder_extra_delay_s = 0.0;  // [s], > 0 when reorder_p > 0
  std::vector<Outage> outages;
  // Samples held at once; beyond it a sample is dropped (dropped_overflow) rather than grow
  // without bound when the consumer stops popping.
  std::uint32_t max_in_flight = 100000;
  // Same seed, same decisions for the same offer sequence. Give each direction its own seed:
  // two directions with equal seeds and equal settings drop exactly the same sample indices.
  std::uint64_t seed = 1;
};

// Throws std::invalid_argument naming the key (under `prefix`; keys from the parameter list,
// link/impairment_fields.hpp), the value and the rule,
// e.g. "link.impair.loss.p = 1.5 must be in [0, 1]". Checks every field, even when
// enabled = false, so a config that is wrong is never silently accepted.
void validate(const ImpairmentConfig& config, const std::string& prefix = "link.impair");

// Reads a jitter trace: one delay [s] per line. Throws std::invalid_argument naming the file,
// the line and the rule ("trace.txt:3: 'abc' is not a number"); an empty trace is an error.
std::vector<double> load_delay_trace(const std::string& path);

// "none" | "uniform" | "normal" | "trace"; "none" | "bernoulli" | "gilbert_elliott".
std::string to_string(JitterKind);
std::string to_string(LossKind);
// Throw std::invalid_argument naming the accepted values.
JitterKind jitter_kind_from_string(const std::string&);
LossKind loss_kind_from_string(const std::string&);

}  // namespace teleop::link
