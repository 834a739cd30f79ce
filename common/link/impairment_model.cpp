#include "link/impairment_model.hpp"

#include <cmath>

namespace teleop::link {
namespace {

constexpr double kPi = 3.14159265358979323846;

TimeNs to_ns(double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); }

// Decorrelates the per-feature seeds derived from one user seed (SplitMix64 finalizer).
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

double ImpairmentCounters::std_delay_s() const {
  if (scheduled < 2) return 0.0;
  const double mean = mean_delay_s();
  const double var = delay_sq_sum_s / scheduled - mean * mean;
  return var > 0.0 ? std::sqrt(var) : 0.0;
}

ImpairmentCore::ImpairmentCore(const ImpairmentConfig& config, std::optional<TimeNs> schedule_start_ns)
    : config_(config),
      schedule_start_ns_(schedule_start_ns),
      delay_ns_(0),
      reorder_extra_ns_(0),
      loss_rng_(mix(config.seed ^ 0x6C6F7373ull)),       // "loss"
      jitter_rng_(mix(config.seed ^ 0x6A697474ull)),     // "jitt"
      duplicate_rng_(mix(config.seed ^ 0x64757065ull)),  // "dupe"
      reorder_rng_(mix(config.seed ^ 0x72656F72ull)) {   // "reor"
  validate(config_);
  delay_ns_ = to_ns(config_.delay_s);
  reorder_extra_ns_ = to_ns(config_.reorder_extra_delay_s);
  for (const auto& o : config_.outages) {
    const TimeNs begin = to_ns(o.start_s);
    outages_ns_.emplace_back(begin, begin + to_ns(o.duration_s));
  }
  if (config_.enabled && config_.jitter.kind == JitterKind::kTrace)
    trace_s_ = load_delay_trace(config_.jitter.trace_file);
  if (schedule_start_ns_) counters_.schedule_start_ns = *schedule_start_ns_;
}

void ImpairmentCore::start_schedule(TimeNs t_ns) {
  if (schedule_start_ns_) return;
  schedule_start_ns_ = t_ns;
  counters_.schedule_start_ns = t_ns;
}

double ImpairmentCore::uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void ImpairmentCore::record_delay(TimeNs delay_ns) {
  const double d = delay_ns * 1e-9;
  ++counters_.scheduled;
  counters_.delay_sum_s += d;
  counters_.delay_sq_sum_s += d * d;
  if (d > counters_.delay_max_s) counters_.delay_max_s = d;
}

// Schedule time: 0 until the schedule starts (and never negative).
bool ImpairmentCore::in_outage(TimeNs t_offer_ns) const {
  const TimeNs t_rel = schedule_start_ns_ ? std::max<TimeNs>(0, t_offer_ns - *schedule_start_ns_) : 0;
  for (const auto& [begin, end] : outages_ns_)
    if (t_rel >= begin && t_rel < end) return true;
  return false;
}

// The loss model; the Gilbert-Elliott state moves on u_state whether or not the sample is lost.
bool ImpairmentCore::lose(double u_loss, double u_state) {
  bool lost = false;
  const LossConfig& loss = config_.loss;
  switch (loss.kind) {
    case LossKind::kNone: break;
    case LossKind::kBernoulli: lost = u_loss < loss.p; break;
    case LossKind::kGilbertElliott:
      lost = u_loss < (ge_bad_ ? loss.loss_in_bad : loss.loss_in_good);
      if (ge_bad_ ? u_state < loss.p_bad_to_good : u_state < loss.p_good_to_bad)
        ge_bad_ = !ge_bad_;
      break;
  }
  return lost;
}

// The jitter of sample k [s].
double ImpairmentCore::jitter_s(std::uint64_t k, double u_jitter_1, double u_jitter_2) const {
  switch (config_.jitter.kind) {
    case JitterKind::kNone: break;
    case JitterKind::kUniform: return config_.jitter.a * (2.0 * u_jitter_1 - 1.0);
    case JitterKind::kNormal:  // Box-Muller; 1 - u keeps the log argument in (0, 1]
      return config_.jitter.a * std::sqrt(-2.0 * std::log(1.0 - u_jitter_1)) *
             std::cos(2.0 * kPi * u_jitter_2);
    case JitterKind::kTrace: return trace_s_[k % trace_s_.size()];
  }
  return 0.0;
}

int ImpairmentCore::decide(TimeNs t_offer_ns, std::size_t in_flight, TimeNs release_ns[2]) {
  const std::uint64_t k = counters_.offered++;
  if (!config_.enabled) {
    release_ns[0] = t_offer_ns;
    record_delay(0);
    return 1;
  }

  // Every stream is advanced by the same number of draws for every sample, whatever is
  // decided below, so the features stay independent and reproducible per sample index.
  const double u_loss = uniform(loss_rng_);
  const double u_state = uniform(loss_rng_);
  const double u_jitter_1 = uniform(jitter_rng_);
  const double u_jitter_2 = uniform(jitter_rng_);
  const double u_duplicate = uniform(duplicate_rng_);
  const double u_reorder = uniform(reorder_rng_);

  if (in_outage(t_offer_ns)) {
    ++counters_.dropped_outage;
    return 0;
  }
  if (lose(u_loss, u_state)) {
    ++counters_.dropped_loss;
    return 0;
  }
  TimeNs delay_ns = std::max<TimeNs>(0, delay_ns_ + to_ns(jitter_s(k, u_jitter_1, u_jitter_2)));
  if (u_reorder < config_.reorder_p) {
    delay_ns += reorder_extra_ns_;
    ++counters_.reordered;
  }
  const int copies = u_duplicate < config_.duplicate_p ? 2 : 1;
  if (in_flight + copies > config_.max_in_flight) {
    ++counters_.dropped_overflow;
    return 0;
  }
  for (int i = 0; i < copies; ++i) {
    release_ns[i] = t_offer_ns + delay_ns;
    record_delay(delay_ns);
  }
  if (copies == 2) ++counters_.duplicated;
  return copies;
}

void ImpairmentCore::on_release(std::uint64_t offer_index) {
  ++counters_.delivered;
  if (released_any_ && offer_index < max_released_index_) ++counters_.out_of_order;
  if (!released_any_ || offer_index > max_released_index_) max_released_index_ = offer_index;
  released_any_ = true;
}

}  // namespace teleop::link
