// Fuzz target: the project's CDR decoder (log/cdr.hpp) followed by sample validation
// (safety/validation.hpp), i.e. what a receiver does with bytes off the wire.
//
// Input: byte 0 picks the message type (bits 0-1: Reference, Feedback, VehicleState, Ping)
// and the mode (bit 2):
//   single   (bit 2 = 0): the rest is one payload of any length;
//   sequence (bit 2 = 1): the rest is records [record byte][payload of the type's encoded
//            size], fed in order into one Validator. Record byte: bits 0-2 the writer id
//            (0..7), bits 3-7 the time since the previous record in steps of 20 ms.
// Oracles besides the sanitizers:
//   * decode either succeeds or fails with a non-empty message naming a payload byte offset;
//   * a decoded sample re-encodes to a payload that decodes to the same bytes again;
//   * safety::check accepts a sample exactly when the documented rules hold (vehicle id,
//     every floating-point field finite, mode 0/1, unit quaternion, per-axis limits);
//   * the Validator accepts a content-valid sample exactly when its sequence is newer than
//     the last seen from that writer and the writer holds the session (safety::WriterSession:
//     the session writer, or any writer once the session writer has been silent longer than
//     the handover time) and the sample is not late (safety::LateFilter, modelled plainly
//     below); stale first, then foreign_writer, then late; its counters add up.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_support.hpp"
#include "log/cdr.hpp"
#include "safety/validation.hpp"

namespace teleop::fuzz {
namespace {

using safety::Verdict;

template <std::size_t N>
bool all_finite(const std::array<double, N>& a) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}
template <std::size_t N>
bool all_within(const std::array<double, N>& a, std::size_t from, std::size_t to, double limit) {
  for (std::size_t i = from; i < to; ++i)
    if (!(std::fabs(a[i]) <= limit)) return false;
  return true;
}
double norm4(const std::array<double, 4>& q) {
  long double s = 0;
  for (double v : q) s += static_cast<long double>(v) * v;
  return static_cast<double>(std::sqrt(s));
}
bool mode_ok(msgs::Mode m) { return m == msgs::Mode::kHold || m == msgs::Mode::kTrack; }

// Quaternion norms within this of the tolerance are not judged: two correct computations
// of the norm may round differently there.
constexpr double kNormSlack = 1e-9;

// 1 = the rules surely hold, 0 = surely violated, -1 = too close to a norm boundary to say.
int rules(const msgs::Reference& r, const safety::ReferenceLimits& l) {
  if (r.header.vehicle_id != kVehicleId || !all_finite(r.p_WSref) || !all_finite(r.q_WSref) ||
      !all_finite(r.v_ref_Sref) || !all_finite(r.w_ref_Sref) || !std::isfinite(r.passivity_energy_J) ||
      !mode_ok(r.mode) ||
      !all_within(r.p_WSref, 0, 3, l.position_abs_max_m) ||
      !all_within(r.v_ref_Sref, 0, 3, l.linear_speed_max_mps) ||
      !all_within(r.w_ref_Sref, 0, 3, l.angular_speed_max_radps))
    return 0;
  const double e = std::fabs(norm4(r.q_WSref) - 1.0);
  if (std::fabs(e - l.quaternion_norm_tolerance) < kNormSlack) return -1;
  return e <= l.quaternion_norm_tolerance;
}
int rules(const msgs::Feedback& f, const safety::FeedbackLimits& l) {
  return f.header.vehicle_id == kVehicleId && all_finite(f.wrench_ext_S) &&
         std::isfinite(f.passivity_energy_J) &&
         all_within(f.wrench_ext_S, 0, 3, l.force_abs_max_N) &&
         all_within(f.wrench_ext_S, 3, 6, l.torque_abs_max_Nm);
}
int rules(const msgs::VehicleState& s, const safety::StateLimits& l) {
  if (s.header.vehicle_id != kVehicleId || !all_finite(s.p_WS) || !all_finite(s.q_WS) ||
      !all_finite(s.v_W) || !all_finite(s.w_S) || !all_finite(s.wrench_ext_S) ||
      !all_finite(s.p_WSref) || !all_finite(s.q_WSref) ||
      !mode_ok(s.mode) || !all_within(s.p_WS, 0, 3, l.position_abs_max_m) ||
      !all_within(s.p_WSref, 0, 3, l.position_abs_max_m) ||
      !all_within(s.v_W, 0, 3, l.linear_speed_max_mps) ||
      !all_within(s.w_S, 0, 3, l.angular_speed_max_radps))
    return 0;
  // Both quaternions (measured attitude and held reference attitude) must be unit.
  const double e = std::fabs(norm4(s.q_WS) - 1.0);
  const double e_ref = std::fabs(norm4(s.q_WSref) - 1.0);
  if (std::fabs(e - l.quaternion_norm_tolerance) < kNormSlack ||
      std::fabs(e_ref - l.quaternion_norm_tolerance) < kNormSlack)
    return -1;
  return e <= l.quaternion_norm_tolerance && e_ref <= l.quaternion_norm_tolerance;
}

template <class T>
struct Checked : std::false_type {};
template <>
struct Checked<msgs::Reference> : std::true_type {
  using Limits = safety::ReferenceLimits;
};
template <>
struct Checked<msgs::Feedback> : std::true_type {
  using Limits = safety::FeedbackLimits;
};
template <>
struct Checked<msgs::VehicleState> : std::true_type {
  using Limits = safety::StateLimits;
};

template <class T>
bool decode_checked(const std::uint8_t* data, std::size_t size, T& out) {
  std::string error;
  const bool ok = log::cdr::decode(data, size, out, error);
  if (!ok && error.find("at payload byte ") == std::string::npos)
    finding("decode failed with a message naming no byte offset: '%s'", error.c_str());
  if (ok && !error.empty()) finding("decode succeeded but set an error: '%s'", error.c_str());
  return ok;
}

template <class T>
void round_trip(const T& sample) {
  std::array<std::uint8_t, 512> first{}, second{};
  const std::size_t n1 = log::cdr::encode(sample, first.data(), first.size());
  if (n1 != log::cdr::encoded_size<T>()) finding("re-encoding gave %zu bytes, not the type's size", n1);
  T again{};
  std::string error;
  if (!log::cdr::decode(first.data(), n1, again, error))
    finding("our own encoding does not decode: %s", error.c_str());
  const std::size_t n2 = log::cdr::encode(again, second.data(), second.size());
  if (n1 != n2 || std::memcmp(first.data(), second.data(), n1) != 0)
    finding("decode(encode(x)) differs from x");
}

template <class T>
void check_single(const std::uint8_t* data, std::size_t size) {
  T sample{};
  if (!decode_checked(data, size, sample)) return;
  round_trip(sample);
  if constexpr (Checked<T>::value) {
    const typename Checked<T>::Limits limits{};
    const Verdict v = safety::check(sample, kVehicleId, limits);
    if (static_cast<int>(v) < 0 || v >= Verdict::kCount || v == Verdict::kStaleSequence || v == Verdict::kLate ||
        v == Verdict::kForeignWriter)
      finding("check returned verdict %d", static_cast<int>(v));
    const int expected = rules(sample, limits);
    if (expected == 1 && v != Verdict::kAccepted)
      finding("check rejected a sample that meets every rule (%s)", safety::to_string(v));
    if (expected == 0 && v == Verdict::kAccepted)
      finding("check accepted a sample that breaks a rule");
  }
}

// safety::LateFilter's documented rule, written out with a list instead of buckets: the
// delay (receive - stamp, clamped to int64) of each sample since the window started, late when
// more than the limit above the smallest received in the current or the 7 previous whole
// seconds; a new writer, a stamp below the previous one, or 8 s without a sample restart it.
struct LateModel {
  static constexpr std::int64_t kSecondNs = 1000000000;
  std::int64_t limit_ns;
  bool started = false;
  std::uint8_t writer = 0;
  std::int64_t last_stamp = 0;
  std::vector<std::pair<std::int64_t, std::int64_t>> window;  // (second received, delay)

  static std::int64_t clamped(__int128 d) {
    const __int128 lo = std::numeric_limits<std::int64_t>::min(), hi = std::numeric_limits<std::int64_t>::max();
    return static_cast<std::int64_t>(d < lo ? lo : d > hi ? hi : d);
  }
  bool late(std::uint8_t w, std::int64_t stamp, std::int64_t now) {
    const std::int64_t second = now / kSecondNs;  // now >= 0 here
    if (!started || w != writer || stamp < last_stamp || second - window.back().first >= 8) window.clear();
    started = true;
    writer = w;
    last_stamp = stamp;
    const std::int64_t delay = clamped(static_cast<__int128>(now) - stamp);
    window.emplace_back(second, delay);
    std::int64_t fastest = delay;
    for (const auto& [s, d] : window)
      if (s > second - 8 && d < fastest) fastest = d;
    return static_cast<__int128>(delay) - fastest > limit_ns;
  }
};

template <class T>
void check_sequence(const std::uint8_t* data, std::size_t size) {
  if constexpr (Checked<T>::value) {
    const typename Checked<T>::Limits limits{};
    constexpr std::int64_t kStepNs = 20000000;       // record byte bits 3-7
    constexpr std::int64_t kHandoverNs = 250000000;  // not a multiple of the step
    constexpr std::int64_t kLateNs = 100000000;      // 5 steps
    safety::Validator<T, typename Checked<T>::Limits> validator(kVehicleId, limits, {kHandoverNs, kLateNs});
    LateModel late{kLateNs};
    const std::size_t payload = log::cdr::encoded_size<T>();
    std::array<bool, 8> seen{};
    std::array<std::uint64_t, 8> last{};
    bool bound = false;
    std::uint8_t session_writer = 0;
    std::int64_t now = 0, heard = 0;
    safety::RejectCounters expected;
    std::uint64_t validated = 0;
    for (std::size_t at = 0; at + 1 + payload <= size; at += 1 + payload) {
      const std::uint8_t writer = data[at] & 7u;
      now += static_cast<std::int64_t>(data[at] >> 3) * kStepNs;
      T sample{};
      if (!decode_checked(data + at + 1, payload, sample)) continue;
      const Verdict content = safety::check(sample, kVehicleId, limits);
      const Verdict v = validator.validate(sample, writer, now);
      ++validated;
      const std::uint64_t seq = sample.header.sequence_number;
      if (content != Verdict::kAccepted) {
        if (v != content) finding("validate gave %s, check gave %s", safety::to_string(v), safety::to_string(content));
      } else {
        const bool newer = !seen[writer] || seq > last[writer];
        const bool admitted = !bound || writer == session_writer || now - heard > kHandoverNs;
        const Verdict want = !newer      ? Verdict::kStaleSequence
                             : !admitted ? Verdict::kForeignWriter
                             : late.late(writer, sample.header.stamp_ns, now) ? Verdict::kLate
                                                                               : Verdict::kAccepted;
        if (v != want)
          finding("writer %u sequence %llu after %llu (session writer %u heard %lld ns ago): validate said %s, "
                  "not %s",
                  writer, static_cast<unsigned long long>(seq), static_cast<unsigned long long>(last[writer]),
                  session_writer, static_cast<long long>(now - heard), safety::to_string(v), safety::to_string(want));
        if (newer) {
          seen[writer] = true;
          last[writer] = seq;
        }
        if (want == Verdict::kAccepted) {
          bound = true;
          session_writer = writer;
          heard = now;
        }
      }
      expected.count(v);
    }
    const auto& counters = validator.counters();
    if (counters.by_verdict != expected.by_verdict || counters.accepted() + counters.rejected() != validated)
      finding("validator counters '%s' do not match the verdicts '%s'", counters.summary().c_str(),
              expected.summary().c_str());
  } else {
    check_single<T>(data, size);
  }
}

template <class T>
void run(bool sequence, const std::uint8_t* data, std::size_t size) {
  if (sequence) {
    check_sequence<T>(data, size);
  } else {
    check_single<T>(data, size);
  }
}

}  // namespace
}  // namespace teleop::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace teleop;
  if (size < 1) return 0;
  const bool sequence = (data[0] & 4u) != 0;
  switch (data[0] & 3u) {
    case 0: fuzz::run<msgs::Reference>(sequence, data + 1, size - 1); break;
    case 1: fuzz::run<msgs::Feedback>(sequence, data + 1, size - 1); break;
    case 2: fuzz::run<msgs::VehicleState>(sequence, data + 1, size - 1); break;
    default: fuzz::run<msgs::Ping>(sequence, data + 1, size - 1); break;
  }
  return 0;
}
