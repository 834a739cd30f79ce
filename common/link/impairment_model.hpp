#pragma once
// The impairment layer's pure core: decides, per offered sample, whether it is dropped
// (loss, outage), duplicated, reordered, and when it is released (delay + jitter). No
// threads, no clock reads, no global RNG: the caller passes the time, so the same model runs
// under a real clock (ImpairedPublisher / ImpairedSubscriber) and under the lockstep
// runner's virtual clock:
//
//   ImpairmentModel<msgs::Reference> link(config, /*t_start_ns=*/0);
//   for (TimeNs t = 0;; t += dt_ns) {          // virtual time, one thread
//     link.offer(reference, t);                // what the station sent at t
//     while (link.pop_due(t, delivered)) ...;  // what the vehicle receives at t
//   }
//
// Released samples are quantized to the caller's pop times; an event-driven caller can pop
// exactly on time with next_release_ns().
//
// Determinism: sample k's fate in each feature (loss, jitter, duplicate, reorder) is a
// function of (seed, k) only. Each feature draws from its own seeded std::mt19937_64 stream,
// a fixed number of draws per offered sample, so e.g. turning duplication on does not change
// which samples are lost. Uniform and normal variates are built from the raw 64-bit output
// (not std::*_distribution), so a seed gives the same decisions with every standard library.

#include <algorithm>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "link/impairment_config.hpp"

namespace teleop::link {

using TimeNs = std::int64_t;  // [ns] on the driving clock (CLOCK_MONOTONIC or virtual)

struct ImpairmentCounters {
  std::uint64_t offered = 0;
  std::uint64_t delivered = 0;  // copies released by pop_due, duplicates included
  std::uint64_t dropped_loss = 0;
  std::uint64_t dropped_outage = 0;
  std::uint64_t dropped_overflow = 0;  // max_in_flight reached
  std::uint64_t duplicated = 0;        // extra copies scheduled
  std::uint64_t reordered = 0;         // samples given reorder_extra_delay_s
  std::uint64_t out_of_order = 0;      // releases after a later-offered sample's release
  // When the outage schedule started [ns, driving clock]; -1 until it starts.
  TimeNs schedule_start_ns = -1;
  // Applied delay (release time - offer time) over every scheduled copy [s].
  std::uint64_t scheduled = 0;
  double delay_sum_s = 0.0;
  double delay_sq_sum_s = 0.0;
  double delay_max_s = 0.0;

  double mean_delay_s() const { return scheduled ? delay_sum_s / scheduled : 0.0; }
  double std_delay_s() const;
};

// The decision logic, independent of the sample type (one compiled copy for all messages).
class ImpairmentCore {
 public:
  // Validates the config (std::invalid_argument naming the key) and loads a jitter trace.
  // `schedule_start_ns`: origin of the outage schedule (Outage), or nullopt to set it later
  // with start_schedule() at the event the caller waits for.
  explicit ImpairmentCore(const ImpairmentConfig& config, std::optional<TimeNs> schedule_start_ns = 0);

  // Starts the outage schedule at t_ns, if it has not started yet (the first call counts).
  void start_schedule(TimeNs t_ns);
  std::optional<TimeNs> schedule_start_ns() const { return schedule_start_ns_; }

  // Decides the fate of the next sample, offered at t_offer_ns while `in_flight` are held.
  // Writes the release times of its copies to release_ns and returns how many (0, 1 or 2).
  int decide(TimeNs t_offer_ns, std::size_t in_flight, TimeNs release_ns[2]);
  // Book-keeping of a release of the sample with this offer index.
  void on_release(std::uint64_t offer_index);

  const ImpairmentCounters& counters() const { return counters_; }
  const ImpairmentConfig& config() const { return config_; }
  std::uint64_t offered() const { return counters_.offered; }

 private:
  double uniform(std::mt19937_64& rng);  // [0, 1)
  void record_delay(TimeNs delay_ns);
  // The stages of decide().
  bool in_outage(TimeNs t_offer_ns) const;
  bool lose(double u_loss, double u_state);
  double jitter_s(std::uint64_t k, double u_jitter_1, double u_jitter_2) const;

  ImpairmentConfig config_;
  std::optional<TimeNs> schedule_start_ns_;
  TimeNs delay_ns_;
  TimeNs reorder_extra_ns_;
  std::vector<std::pair<TimeNs, TimeNs>> outages_ns_;  // [begin, end) from t_start
  std::vector<double> trace_s_;
  std::mt19937_64 loss_rng_, jitter_rng_, duplicate_rng_, reorder_rng_;
  bool ge_bad_ = false;  // Gilbert-Elliott state
  bool released_any_ = false;
  std::uint64_t max_released_index_ = 0;
  ImpairmentCounters counters_;
};

// Where a released copy came from.
struct ReleaseInfo {
  TimeNs offer_ns = 0;    // when it was offered
  TimeNs release_ns = 0;  // when it was due (<= the pop time)
  std::uint64_t offer_index = 0;
  bool duplicate = false;  // the second copy of a duplicated sample
};

template <class T>
class ImpairmentModel {
 public:
  // schedule_start_ns: origin of the outage windows, or nullopt: start_schedule() sets it.
  explicit ImpairmentModel(const ImpairmentConfig& config, std::optional<TimeNs> schedule_start_ns = 0)
      : core_(config, schedule_start_ns) {
    // Enough for ~4 s at 1 kHz before the first reallocation.
    heap_.reserve(std::min<std::size_t>(config.max_in_flight, 4096));
  }

  void offer(const T& sample, TimeNs t_now_ns) {
    TimeNs release_ns[2];
    const std::uint64_t index = core_.offered();
    const int n = core_.decide(t_now_ns, heap_.size(), release_ns);
    for (int i = 0; i < n; ++i) {
      heap_.push_back(Entry{release_ns[i], next_order_++, t_now_ns, index, i == 1, sample});
      std::push_heap(heap_.begin(), heap_.end(), Later{});
    }
  }

  // Releases the earliest sample due at t_now_ns (release time <= t_now_ns); false if none.
  // Samples due at the same time come out in the order they were scheduled.
  bool pop_due(TimeNs t_now_ns, T& out, ReleaseInfo* info = nullptr) {
    if (heap_.empty() || heap_.front().release_ns > t_now_ns) return false;
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    Entry& e = heap_.back();
    out = e.sample;
    if (info) *info = ReleaseInfo{e.offer_ns, e.release_ns, e.index, e.duplicate};
    core_.on_release(e.index);
    heap_.pop_back();
    return true;
  }

  // The outage schedule's start (ImpairmentCore::start_schedule).
  void start_schedule(TimeNs t_ns) { core_.start_schedule(t_ns); }
  std::optional<TimeNs> schedule_start_ns() const { return core_.schedule_start_ns(); }

  std::optional<TimeNs> next_release_ns() const {
    if (heap_.empty()) return std::nullopt;
    return heap_.front().release_ns;
  }
  std::size_t in_flight() const { return heap_.size(); }
  const ImpairmentCounters& counters() const { return core_.counters(); }
  const ImpairmentConfig& config() const { return core_.config(); }

 private:
  struct Entry {
    TimeNs release_ns;
    std::uint64_t order;  // ties in release time keep scheduling order
    TimeNs offer_ns;
    std::uint64_t index;
    bool duplicate;
    T sample;
  };
  struct Later {  // min-heap on (release_ns, order)
    bool operator()(const Entry& a, const Entry& b) const {
      return a.release_ns != b.release_ns ? a.release_ns > b.release_ns : a.order > b.order;
    }
  };

  ImpairmentCore core_;
  std::vector<Entry> heap_;
  std::uint64_t next_order_ = 0;
};

}  // namespace teleop::link
