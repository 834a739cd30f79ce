#pragma once
// Helpers shared by the Cyclone backend tests: an event log fed by the transport's handler,
// polling with generous deadlines (this machine is noisy), and sample factories whose
// every field differs so a swapped or dropped field shows up.

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "transport/transport.hpp"

namespace teleop::transport::test {

class EventLog {
 public:
  EventHandler handler() {
    return [this](const Event& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      events_.push_back(e);
    };
  }
  int count(EventKind kind) const {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& e : events_) n += e.kind == kind;
    return n;
  }
  bool any(const std::function<bool(const Event&)>& pred) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& e : events_)
      if (pred(e)) return true;
    return false;
  }
  std::vector<Event> of(EventKind kind) const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<Event> out;
    for (const auto& e : events_)
      if (e.kind == kind) out.push_back(e);
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Event> events_;
};

inline bool eventually(const std::function<bool()>& pred,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return pred();
}

inline ParticipantConfig loopback_config(std::uint32_t domain_id, const char* name) {
  ParticipantConfig c;
  c.vendor = Vendor::kCycloneDds;
  c.domain_id = domain_id;
  c.name = name;
  c.loopback_only = true;
  return c;
}

// Distinct, non-default, non-integral values in every field.
inline msgs::Reference sample_reference(std::uint64_t seq) {
  msgs::Reference r;
  r.header = {7, seq, 1'000'000'007LL + static_cast<std::int64_t>(seq)};
  r.p_ref_W = {0.25, -1.5, 3.125};
  r.q_W_Sref = {0.5, -0.5, 0.5, -0.5};
  r.v_ref_S = {0.01, 0.02, -0.03};
  r.w_ref_S = {-0.4, 0.5, 0.6};
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = 42;
  return r;
}
inline msgs::Feedback sample_feedback(std::uint64_t seq) {
  msgs::Feedback f;
  f.header = {8, seq, -123456789LL};
  f.wrench_ext_S = {1.5, -2.5, 3.5, -0.125, 0.25, -0.375};
  f.in_contact = true;
  f.echo_sequence = 99'000'000'001ULL;
  f.echo_stamp_ns = 5'000'000'000'123LL;
  f.echo_held_ns = 777;
  return f;
}
inline msgs::VehicleState sample_state(std::uint64_t seq) {
  msgs::VehicleState s;
  s.header = {9, seq, 31415926535LL};
  s.p_W_S = {10.5, -20.25, 1.75};
  s.q_W_S = {0.7071067811865476, 0.0, 0.7071067811865476, 0.0};
  s.v_W = {0.1, -0.2, 0.3};
  s.w_S = {-0.01, 0.02, -0.03};
  s.wrench_ext_S = {6.0, 5.0, 4.0, 3.0, 2.0, 1.0};
  s.mode = msgs::Mode::kTrack;
  s.anchor_id = 3;
  s.references_valid = 1'000'001;
  s.references_rejected = 17;
  s.reference_timeouts = 2;
  s.deadline_missed = 5;
  s.r_ST_S = {0.6, 0.05, -0.12};
  return s;
}
inline msgs::Ping sample_ping(std::uint64_t seq) {
  msgs::Ping p;
  p.header = {10, seq, 2718281828LL};
  p.echo_sequence = seq + 1000;
  p.echo_stamp_ns = -42;
  return p;
}

}  // namespace teleop::transport::test
