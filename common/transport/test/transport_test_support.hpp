#pragma once
// Shared by every transport test (the contract suite and the vendor folders): the one event
// log fed by the transport's handler, the loopback test participant of each backend, sample
// factories whose every field is non-default and distinct, and the matched-on-both-sides wait.
// Bounded waits are tests/support/wait.hpp's (testing::wait_until, testing::kDiscoveryBound).

#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "transport/transport.hpp"
#include "wait.hpp"

namespace teleop::transport::test {

// Delivery bound for one sample already in flight between matched endpoints: loopback takes
// < 1 ms idle; 5 s covers a 2-core machine loaded by parallel builds and tests.
constexpr std::chrono::milliseconds kDeliveryBound{5000};

// Thread-safe record of the events one entity reported.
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

// The loopback test profile of `vendor` on `domain_id` (a dedicated id per test binary, so
// parallel runs never cross): 127.0.0.1 only, unicast discovery, no shared memory, so samples
// really cross the UDP stack. In-process: its domain, no sockets.
inline ParticipantConfig loopback_config(Vendor vendor, std::uint32_t domain_id, const std::string& name) {
  if (vendor == Vendor::kInProc) return inproc_config(domain_id);
  ParticipantConfig c;
  c.vendor = vendor;
  c.domain_id = domain_id;
  c.name = name;
  c.loopback_only = true;
  c.shared_memory = false;
  return c;
}

// Waits until the writer and the reader have each matched the other, each in its own view
// (>= 1 peer). "" on success, else wait_matched's message naming the side that did not.
template <class T>
std::string wait_matched(const Publisher<T>& pub, const Subscriber<T>& sub) {
  return testing::wait_matched({{pub.topic(), "writer", [&] { return pub.matched_count(); }},
                                {sub.topic(), "reader", [&] { return sub.matched_count(); }}},
                               testing::kDiscoveryBound);
}

// Creates the empty file `path`: the go signal of dds_rogue_writer --go-file.
inline void touch(const std::string& path) { std::ofstream(path).flush(); }

// Distinct, non-default, non-integral values in every field (a swapped or dropped field shows).
inline msgs::Reference sample_reference(std::uint64_t seq) {
  msgs::Reference r;
  r.header = {7, seq, 1'000'000'007LL + static_cast<std::int64_t>(seq)};
  r.p_WSref = {0.25, -1.5, 3.125};
  r.q_WSref = {0.5, -0.5, 0.5, -0.5};
  r.v_ref_Sref = {0.01, 0.02, -0.03};
  r.w_ref_Sref = {-0.4, 0.5, 0.6};
  r.mode = msgs::Mode::kTrack;
  r.anchor_id = 42;
  r.passivity_energy_J = -0.0625;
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
  f.passivity_energy_J = 1.0625;
  return f;
}
inline msgs::VehicleState sample_state(std::uint64_t seq) {
  msgs::VehicleState s;
  s.header = {9, seq, 31415926535LL};
  s.p_WS = {10.5, -20.25, 1.75};
  s.q_WS = {0.7071067811865476, 0.0, 0.7071067811865476, 0.0};
  s.v_W = {0.1, -0.2, 0.3};
  s.w_S = {-0.01, 0.02, -0.03};
  s.wrench_ext_S = {6.0, 5.0, 4.0, 3.0, 2.0, 1.0};
  s.mode = msgs::Mode::kTrack;
  s.anchor_id = 3;
  s.references_valid = 1'000'000'000'000ULL;
  s.references_rejected = 17;
  s.reference_timeouts = 2;
  s.deadline_missed = 5;
  s.p_WSref = {-3.5, 4.25, 0.875};
  s.q_WSref = {0.0, 0.0, 0.0, 1.0};
  s.r_ST_S = {0.6, 0.05, -0.12};
  return s;
}
inline msgs::Ping sample_ping(std::uint64_t seq) {
  msgs::Ping p;
  p.header = {10, seq, 2718281828LL};
  p.echo_sequence = 0xFFFFFFFFFFFFFFF0ULL - seq;
  p.echo_stamp_ns = -42;
  return p;
}

}  // namespace teleop::transport::test
