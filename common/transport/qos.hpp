#pragma once
// Vendor-neutral QoS. Every policy here is applied explicitly by every backend, because the
// vendors' defaults differ (e.g. Fast DDS writers default to TRANSIENT_LOCAL, Cyclone's to
// VOLATILE). Durations are std::chrono; "infinite" is std::nullopt.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace teleop::transport {

using Nanos = std::chrono::nanoseconds;

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };
enum class HistoryKind { kKeepLast, kKeepAll };
enum class LivelinessKind { kAutomatic, kManualByParticipant, kManualByTopic };

struct Qos {
  Reliability reliability = Reliability::kBestEffort;
  Nanos max_blocking_time = std::chrono::milliseconds(1);  // reliable writers only
  Durability durability = Durability::kVolatile;
  HistoryKind history = HistoryKind::kKeepLast;
  std::int32_t depth = 1;                                  // KEEP_LAST only, >= 1
  std::optional<Nanos> deadline;                           // nullopt = infinite
  std::optional<Nanos> lifespan;                           // nullopt = infinite
  LivelinessKind liveliness = LivelinessKind::kAutomatic;
  std::optional<Nanos> liveliness_lease;                   // nullopt = infinite
  Nanos heartbeat_period = std::chrono::milliseconds(20);  // reliable writers only
};

// 1 kHz streams (Reference, Feedback): the newest sample is all that matters. No deadline:
// the vendors restart their deadline timers on every sample (Fast DDS: 25 -> 11 % of a core
// per service at 1 kHz, docs/cost.md) and the services' watchdogs do the safety; as the
// deployed configs, so a peer built on this default matches their writers.
inline Qos high_rate_qos() {
  Qos q;
  q.reliability = Reliability::kBestEffort;
  q.durability = Durability::kVolatile;
  q.history = HistoryKind::kKeepLast;
  q.depth = 1;
  return q;
}

// Low-rate state and mode: reliable, short heartbeat so a lost sample is repaired within
// a few periods (Fast DDS's default 3 s heartbeat stalls a lossy reliable stream).
inline Qos state_qos() {
  Qos q;
  q.reliability = Reliability::kReliable;
  q.max_blocking_time = std::chrono::milliseconds(1);
  q.durability = Durability::kVolatile;
  q.history = HistoryKind::kKeepLast;
  q.depth = 4;
  q.heartbeat_period = std::chrono::milliseconds(20);
  return q;
}

// The config spellings: best_effort, reliable, volatile, transient_local, keep_last, ...
inline std::string to_string(Reliability r) {
  return r == Reliability::kReliable ? "reliable" : "best_effort";
}
inline std::string to_string(Durability d) {
  return d == Durability::kTransientLocal ? "transient_local" : "volatile";
}
inline std::string to_string(HistoryKind h) {
  return h == HistoryKind::kKeepAll ? "keep_all" : "keep_last";
}
inline std::string to_string(LivelinessKind l) {
  switch (l) {
    case LivelinessKind::kAutomatic: return "automatic";
    case LivelinessKind::kManualByParticipant: return "manual_by_participant";
    case LivelinessKind::kManualByTopic: return "manual_by_topic";
  }
  return "unknown";
}

}  // namespace teleop::transport
