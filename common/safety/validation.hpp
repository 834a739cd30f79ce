#pragma once
// Validation of every received sample before it may reach a controller or a device.
//
// A sample is accepted only if it is for our vehicle id, every number is finite, it is
// within the configured limits, its sequence number is newer than the last one seen from the
// same writer, and it comes from the stream's session writer (WriterSession below: one writer
// at a time commands a stream; another is heard only after the first has been silent longer
// than the receiver's watchdog), and it is not late (LateFilter below: it did not wait much
// longer on the way than the stream's recent samples did). A rejected sample is counted by
// reason and dropped: nothing of it is applied. A stamp (the sender's clock) is never compared
// with our clock itself, only receive - stamp with its own recent minimum, so no clock
// synchronisation between hosts is needed; freshness of the stream as a whole is the
// receiver's watchdog business (its own steady clock).

#include <array>
#include <cstdint>
#include <string>

#include "msgs/messages.hpp"
#include "msgs/watchdog.hpp"

namespace teleop::safety {

enum class Verdict : std::uint8_t {
  kAccepted = 0,
  kWrongVehicle,
  kNonFinite,
  kOutOfRange,
  kBadQuaternion,
  kBadMode,
  kStaleSequence,  // sequence <= last seen from this writer (duplicate or old)
  kForeignWriter,  // valid, but not from the session writer while that one is alive
  kLate,           // waited longer on the way than the stream's recent samples (LateFilter)
  kCount
};

const char* to_string(Verdict);

struct ReferenceLimits {
  double position_abs_max_m = 1000.0;     // |p_WSref| per axis
  double linear_speed_max_mps = 2.0;      // |v_ref_Sref| per axis
  double angular_speed_max_radps = 2.0;   // |w_ref_Sref| per axis
  double quaternion_norm_tolerance = 1e-3;
};

struct FeedbackLimits {
  double force_abs_max_N = 200.0;    // |f| per axis
  double torque_abs_max_Nm = 100.0;  // |tau| per axis
};

struct StateLimits {
  double position_abs_max_m = 1000.0;
  double linear_speed_max_mps = 20.0;
  double angular_speed_max_radps = 20.0;
  double quaternion_norm_tolerance = 1e-3;
};

// Counts per verdict. Plain data so it can be copied into telemetry.
struct RejectCounters {
  std::array<std::uint64_t, static_cast<std::size_t>(Verdict::kCount)> by_verdict{};
  std::uint64_t accepted() const { return by_verdict[0]; }
  std::uint64_t rejected() const;
  void count(Verdict v) { ++by_verdict[static_cast<std::size_t>(v)]; }
  std::string summary() const;  // "accepted=10 wrong_vehicle=0 non_finite=2 ..."
};

Verdict check(const msgs::Reference&, std::uint32_t vehicle_id, const ReferenceLimits&);
Verdict check(const msgs::Feedback&, std::uint32_t vehicle_id, const FeedbackLimits&);
Verdict check(const msgs::VehicleState&, std::uint32_t vehicle_id, const StateLimits&);

// Sequence numbers per writer. A small fixed table: no allocation after construction. A new
// writer (e.g. a restarted peer) starts its own sequence; when the table is full the oldest
// entry is recycled.
class SequenceTracker {
 public:
  // True (and remembered) if `sequence` is newer than the last accepted from `writer_id`.
  bool accept(std::uint64_t writer_id, std::uint64_t sequence);
  void reset();

 private:
  struct Entry {
    std::uint64_t writer_id = 0;
    std::uint64_t last_sequence = 0;
    std::uint64_t last_use = 0;
    bool used = false;
  };
  std::array<Entry, 8> entries_{};
  std::uint64_t clock_ = 0;
};

// Which writer commands a stream. The first writer with a valid sample becomes the session
// writer; a valid sample of any other writer is refused while the session writer has been
// heard within `handover_after_ns` (receiver's steady clock). After that silence the next
// valid writer takes the session over: a restarted peer (new process, new writer) resumes,
// and a second writer on the domain (a rogue, or a second station for the same vehicle id)
// can never interleave its samples with a live session. The handover time must exceed the
// receiver's watchdog, so the receiver is already in its safe state (vehicle: hold, which
// needs a re-arm at the held pose to leave) when a new writer is first heard.
//
// On an open DDS domain a writer's identity is not authenticated; DDS Security
// (deploy/security) is what keeps strangers off the domain. This binding keeps the
// receiver's behaviour well defined when several writers do reach it.
class WriterSession {
 public:
  static constexpr std::int64_t kDefaultHandoverNs = 250000000;  // 0.25 s

  explicit WriterSession(std::int64_t handover_after_ns = kDefaultHandoverNs)
      : handover_after_ns_(handover_after_ns) {}
  // True if `writer_id` may command the stream now (and then it is, or becomes, the session
  // writer, heard at `now_ns`).
  bool admit(std::uint64_t writer_id, std::int64_t now_ns);
  // What admit() would say, without hearing the writer.
  bool would_admit(std::uint64_t writer_id, std::int64_t now_ns) const {
    return !bound_ || writer_id == writer_id_ || now_ns - last_heard_ns_ > handover_after_ns_;
  }
  // Writers that held the session so far (1 for an undisturbed session, +1 per handover).
  std::uint64_t sessions() const { return sessions_; }
  std::int64_t handover_after_ns() const { return handover_after_ns_; }

 private:
  std::int64_t handover_after_ns_;
  bool bound_ = false;
  std::uint64_t writer_id_ = 0;
  std::int64_t last_heard_ns_ = 0;
  std::uint64_t sessions_ = 0;
};

// Whether a sample arrives late, without synchronised clocks. receive - stamp is the
// sample's one-way delay plus the offset between the sender's and the receiver's steady
// clocks, which is constant up to drift. Its minimum over the last seconds is that offset plus
// the fastest delay seen. A sample whose receive - stamp exceeds that minimum by more than
// `late_after_ns` (the receiver's watchdog timeout) waited that much longer than the fastest
// of its predecessors: in a socket backlog behind a stalled process, or a queue in the
// network. Applied, it would be an old command presented as a new one.
//
// The window is the current and the kBuckets - 1 previous whole seconds of the receiver's
// clock. That is long enough to remember the normal delay across a stall of several seconds,
// and short enough for drift not to matter (< 100 ppm: < 1 ms). A delay that rises for good by
// more than `late_after_ns` (a new route) is refused until the window has forgotten the old
// one, at most kBuckets s; the receiver is in its safe state meanwhile. A new writer, a
// silence as long as the window, or a stamp older than the writer's previous one starts a new
// window: a backlog's stamps still rise sample by sample, while a sender clock that jumped
// back (a steady clock does not, a faulty one may) would otherwise pass for a delay of the
// jump's size. No allocation.
class LateFilter {
 public:
  static constexpr std::int64_t kDefaultLateAfterNs = msgs::kWatchdogTimeoutNs;  // the deployed watchdogs
  static constexpr int kBuckets = 8;
  static constexpr std::int64_t kBucketNs = 1000000000;  // 1 s

  explicit LateFilter(std::int64_t late_after_ns = kDefaultLateAfterNs) : late_after_ns_(late_after_ns) {}
  // Notes the sample's delay, then true if it is late against the window (itself included).
  bool late(std::uint64_t writer_id, std::int64_t stamp_ns, std::int64_t now_ns);
  std::int64_t late_after_ns() const { return late_after_ns_; }

 private:
  void restart(std::uint64_t writer_id, std::int64_t bucket);
  std::int64_t& slot(std::int64_t bucket) {
    return min_delay_ns_[static_cast<std::size_t>(((bucket % kBuckets) + kBuckets) % kBuckets)];
  }

  std::int64_t late_after_ns_;
  bool started_ = false;
  std::uint64_t writer_id_ = 0;
  std::int64_t last_stamp_ns_ = 0;
  std::int64_t newest_bucket_ = 0;
  std::array<std::int64_t, kBuckets> min_delay_ns_{};  // by bucket index mod kBuckets
};

// The receiver's timing rules of one stream.
struct ReceiveTiming {
  std::int64_t writer_handover_ns = WriterSession::kDefaultHandoverNs;  // validation.writer_handover_s
  std::int64_t late_after_ns = LateFilter::kDefaultLateAfterNs;         // the stream's watchdog timeout
};

// Content check, then sequence check, then the writer session, then lateness; counts the
// verdict. The sequence is recorded for every sample whose content passed (a foreign writer's
// duplicates are stale too); the delay of every sample the session would admit; only
// accepted samples keep the session writer alive.
template <class T, class Limits>
class Validator {
 public:
  Validator(std::uint32_t vehicle_id, const Limits& limits, const ReceiveTiming& timing = {})
      : vehicle_id_(vehicle_id), limits_(limits), session_(timing.writer_handover_ns), late_(timing.late_after_ns) {}
  // `now_ns`: the receiver's steady clock when the sample was taken.
  Verdict validate(const T& sample, std::uint64_t writer_id, std::int64_t now_ns) {
    Verdict v = check(sample, vehicle_id_, limits_);
    if (v == Verdict::kAccepted && !sequences_.accept(writer_id, sample.header.sequence_number))
      v = Verdict::kStaleSequence;
    if (v == Verdict::kAccepted && !session_.would_admit(writer_id, now_ns)) v = Verdict::kForeignWriter;
    if (v == Verdict::kAccepted && late_.late(writer_id, sample.header.stamp_ns, now_ns)) v = Verdict::kLate;
    if (v == Verdict::kAccepted) session_.admit(writer_id, now_ns);
    counters_.count(v);
    return v;
  }
  const RejectCounters& counters() const { return counters_; }
  const WriterSession& session() const { return session_; }

 private:
  std::uint32_t vehicle_id_;
  Limits limits_;
  SequenceTracker sequences_;
  WriterSession session_;
  LateFilter late_;
  RejectCounters counters_;
};

using ReferenceValidator = Validator<msgs::Reference, ReferenceLimits>;
using FeedbackValidator = Validator<msgs::Feedback, FeedbackLimits>;
using StateValidator = Validator<msgs::VehicleState, StateLimits>;

}  // namespace teleop::safety
