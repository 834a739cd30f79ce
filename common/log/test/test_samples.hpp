#pragma once
// Deterministic, all-fields-distinct samples of every recordable type for the log tests.

#include <cstdint>
#include <random>

#include "log/signals.hpp"
#include "msgs/messages.hpp"

namespace teleop::log::test {

class SampleMaker {
 public:
  explicit SampleMaker(std::uint32_t seed) : rng_(seed) {}

  double d() { return std::uniform_real_distribution<double>(-1e3, 1e3)(rng_); }
  std::uint64_t u() { return rng_(); }
  template <std::size_t N>
  std::array<double, N> ds() {
    std::array<double, N> a{};
    for (auto& x : a) x = d();
    return a;
  }
  msgs::SampleHeader header(std::uint64_t seq) {
    return {static_cast<std::uint32_t>(u()), seq, static_cast<std::int64_t>(u() >> 1)};
  }
  msgs::Reference reference(std::uint64_t seq) {
    msgs::Reference r;
    r.header = header(seq);
    r.p_WSref = ds<3>();
    r.q_WSref = ds<4>();
    r.v_ref_Sref = ds<3>();
    r.w_ref_Sref = ds<3>();
    r.mode = (seq % 2) ? msgs::Mode::kTrack : msgs::Mode::kHold;
    r.anchor_id = static_cast<std::uint32_t>(u());
    return r;
  }
  msgs::Feedback feedback(std::uint64_t seq) {
    msgs::Feedback f;
    f.header = header(seq);
    f.wrench_ext_S = ds<6>();
    f.in_contact = seq % 3 == 0;
    f.echo_sequence = u();
    f.echo_stamp_ns = -static_cast<std::int64_t>(u() >> 2);
    f.echo_held_ns = static_cast<std::int64_t>(u() >> 3);
    return f;
  }
  msgs::VehicleState vehicle_state(std::uint64_t seq) {
    msgs::VehicleState v;
    v.header = header(seq);
    v.p_WS = ds<3>();
    v.q_WS = ds<4>();
    v.v_W = ds<3>();
    v.w_S = ds<3>();
    v.wrench_ext_S = ds<6>();
    v.mode = msgs::Mode::kTrack;
    v.anchor_id = static_cast<std::uint32_t>(u());
    v.references_valid = u();
    v.references_rejected = u();
    v.reference_timeouts = u();
    v.deadline_missed = u();
    v.r_ST_S = ds<3>();
    return v;
  }
  msgs::Ping ping(std::uint64_t seq) {
    msgs::Ping p;
    p.header = header(seq);
    p.echo_sequence = u();
    p.echo_stamp_ns = static_cast<std::int64_t>(u() >> 1);
    return p;
  }
  signals::Pose pose() { return {static_cast<std::int64_t>(u() >> 1), ds<3>(), ds<4>()}; }
  signals::Twist twist() { return {static_cast<std::int64_t>(u() >> 1), ds<6>()}; }
  signals::Wrench wrench() { return {static_cast<std::int64_t>(u() >> 1), ds<6>()}; }
  signals::ModeSignal mode() {
    return {static_cast<std::int64_t>(u() >> 1), static_cast<std::uint8_t>(u() % 2),
            static_cast<std::uint32_t>(u())};
  }
  signals::Counters counters() {
    signals::Counters c;
    c.stamp_ns = static_cast<std::int64_t>(u() >> 1);
    for (auto& v : c.values) v = u();
    return c;
  }
  signals::LinkCounters link_counters() {
    return {static_cast<std::int64_t>(u() >> 1), u(), u(), u(), u(), u(), u()};
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace teleop::log::test

namespace teleop::log::signals {
inline bool operator==(const Pose& a, const Pose& b) {
  return a.stamp_ns == b.stamp_ns && a.p == b.p && a.q == b.q;
}
inline bool operator==(const Twist& a, const Twist& b) {
  return a.stamp_ns == b.stamp_ns && a.twist == b.twist;
}
inline bool operator==(const Wrench& a, const Wrench& b) {
  return a.stamp_ns == b.stamp_ns && a.wrench == b.wrench;
}
inline bool operator==(const ModeSignal& a, const ModeSignal& b) {
  return a.stamp_ns == b.stamp_ns && a.mode == b.mode && a.anchor_id == b.anchor_id;
}
inline bool operator==(const Counters& a, const Counters& b) {
  return a.stamp_ns == b.stamp_ns && a.values == b.values;
}
inline bool operator==(const LinkCounters& a, const LinkCounters& b) {
  return a.stamp_ns == b.stamp_ns && a.offered == b.offered && a.delivered == b.delivered &&
         a.dropped == b.dropped && a.duplicated == b.duplicated && a.reordered == b.reordered &&
         a.delayed == b.delayed;
}
}  // namespace teleop::log::signals
