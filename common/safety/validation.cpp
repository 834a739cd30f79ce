#include "safety/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleop::safety {
namespace {

template <std::size_t N>
bool finite(const std::array<double, N>& a) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

template <std::size_t N>
bool within(const std::array<double, N>& a, std::size_t from, std::size_t to, double limit) {
  for (std::size_t i = from; i < to; ++i)
    if (std::abs(a[i]) > limit) return false;
  return true;
}

// a - b, clamped to the int64 range (stamps are the peer's: any value).
std::int64_t saturating_sub(std::int64_t a, std::int64_t b) {
  std::int64_t d;
  if (!__builtin_sub_overflow(a, b, &d)) return d;
  return b < 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a / b - (a % b < 0 ? 1 : 0); }

bool unit(const std::array<double, 4>& q, double tol) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::abs(n - 1.0) <= tol;
}

bool valid_mode(msgs::Mode m) { return m == msgs::Mode::kHold || m == msgs::Mode::kTrack; }

}  // namespace

const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kAccepted: return "accepted";
    case Verdict::kWrongVehicle: return "wrong_vehicle";
    case Verdict::kNonFinite: return "non_finite";
    case Verdict::kOutOfRange: return "out_of_range";
    case Verdict::kBadQuaternion: return "bad_quaternion";
    case Verdict::kBadMode: return "bad_mode";
    case Verdict::kStaleSequence: return "stale_sequence";
    case Verdict::kForeignWriter: return "foreign_writer";
    case Verdict::kLate: return "late";
    case Verdict::kCount: break;
  }
  return "unknown";
}

std::uint64_t RejectCounters::rejected() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < by_verdict.size(); ++i) n += by_verdict[i];
  return n;
}

std::string RejectCounters::summary() const {
  std::string s;
  for (std::size_t i = 0; i < by_verdict.size(); ++i) {
    if (i) s += ' ';
    s += to_string(static_cast<Verdict>(i));
    s += '=';
    s += std::to_string(by_verdict[i]);
  }
  return s;
}

Verdict check(const msgs::Reference& r, std::uint32_t vehicle_id, const ReferenceLimits& l) {
  if (r.header.vehicle_id != vehicle_id) return Verdict::kWrongVehicle;
  if (!finite(r.p_WSref) || !finite(r.q_WSref) || !finite(r.v_ref_Sref) || !finite(r.w_ref_Sref) ||
      !std::isfinite(r.passivity_energy_J))
    return Verdict::kNonFinite;
  if (!valid_mode(r.mode)) return Verdict::kBadMode;
  if (!unit(r.q_WSref, l.quaternion_norm_tolerance)) return Verdict::kBadQuaternion;
  if (!within(r.p_WSref, 0, 3, l.position_abs_max_m) ||
      !within(r.v_ref_Sref, 0, 3, l.linear_speed_max_mps) ||
      !within(r.w_ref_Sref, 0, 3, l.angular_speed_max_radps))
    return Verdict::kOutOfRange;
  return Verdict::kAccepted;
}

Verdict check(const msgs::Feedback& f, std::uint32_t vehicle_id, const FeedbackLimits& l) {
  if (f.header.vehicle_id != vehicle_id) return Verdict::kWrongVehicle;
  if (!finite(f.wrench_ext_S) || !std::isfinite(f.passivity_energy_J)) return Verdict::kNonFinite;
  if (!within(f.wrench_ext_S, 0, 3, l.force_abs_max_N) ||
      !within(f.wrench_ext_S, 3, 6, l.torque_abs_max_Nm))
    return Verdict::kOutOfRange;
  return Verdict::kAccepted;
}

Verdict check(const msgs::VehicleState& s, std::uint32_t vehicle_id, const StateLimits& l) {
  if (s.header.vehicle_id != vehicle_id) return Verdict::kWrongVehicle;
  if (!finite(s.p_WS) || !finite(s.q_WS) || !finite(s.v_W) || !finite(s.w_S) ||
      !finite(s.wrench_ext_S) || !finite(s.p_WSref) || !finite(s.q_WSref))
    return Verdict::kNonFinite;
  if (!valid_mode(s.mode)) return Verdict::kBadMode;
  if (!unit(s.q_WS, l.quaternion_norm_tolerance) || !unit(s.q_WSref, l.quaternion_norm_tolerance))
    return Verdict::kBadQuaternion;
  if (!within(s.p_WS, 0, 3, l.position_abs_max_m) || !within(s.p_WSref, 0, 3, l.position_abs_max_m) || !within(s.v_W, 0, 3, l.linear_speed_max_mps) ||
      !within(s.w_S, 0, 3, l.angular_speed_max_radps))
    return Verdict::kOutOfRange;
  return Verdict::kAccepted;
}

bool SequenceTracker::accept(std::uint64_t writer_id, std::uint64_t sequence) {
  ++clock_;
  Entry* slot = nullptr;
  for (auto& e : entries_) {
    if (e.used && e.writer_id == writer_id) {
      if (sequence <= e.last_sequence) return false;
      e.last_sequence = sequence;
      e.last_use = clock_;
      return true;
    }
    if (!slot || (!e.used && slot->used) || (e.used == slot->used && e.last_use < slot->last_use))
      slot = &e;
  }
  *slot = Entry{writer_id, sequence, clock_, true};
  return true;
}

void SequenceTracker::reset() { entries_ = {}; }

bool WriterSession::admit(std::uint64_t writer_id, std::int64_t now_ns) {
  if (!would_admit(writer_id, now_ns)) return false;
  if (!bound_ || writer_id != writer_id_) ++sessions_;
  bound_ = true;
  writer_id_ = writer_id;
  last_heard_ns_ = now_ns;
  return true;
}

void LateFilter::restart(std::uint64_t writer_id, std::int64_t bucket) {
  started_ = true;
  writer_id_ = writer_id;
  newest_bucket_ = bucket;
  min_delay_ns_.fill(std::numeric_limits<std::int64_t>::max());
}

bool LateFilter::late(std::uint64_t writer_id, std::int64_t stamp_ns, std::int64_t now_ns) {
  const std::int64_t delay = saturating_sub(now_ns, stamp_ns);
  const std::int64_t bucket = floor_div(now_ns, kBucketNs);
  if (!started_ || writer_id != writer_id_ || stamp_ns < last_stamp_ns_ || bucket - newest_bucket_ >= kBuckets)
    restart(writer_id, bucket);
  last_stamp_ns_ = stamp_ns;
  while (newest_bucket_ < bucket) slot(++newest_bucket_) = std::numeric_limits<std::int64_t>::max();  // left the window
  std::int64_t& newest = slot(newest_bucket_);
  newest = std::min(newest, delay);
  const std::int64_t fastest = *std::min_element(min_delay_ns_.begin(), min_delay_ns_.end());
  return saturating_sub(delay, fastest) > late_after_ns_;
}

}  // namespace teleop::safety
