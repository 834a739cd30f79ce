#pragma once
// Which remote participants a secure participant discovered, and whether DDS Security
// authenticated them in time. Without this, a peer that is discovered but never authenticates
// is a silent never-match: e.g. a Fast DDS 2.9 participant that initiates the PKI-DH handshake
// with a Cyclone DDS 0.10 one waits for a reply forever (docs/security.md). A peer that is
// refused, or still not authenticated `timeout` after it was discovered, is reported once.
//
//   AuthenticationWatch    the bookkeeping: explicit time, no thread, no lock (unit-tested).
//   AuthenticationMonitor  what a backend owns: its discovery/authentication callbacks (any
//                          vendor thread) call it, and its own timer thread reports the peers
//                          whose time ran out. The handler runs on either thread, never under
//                          the monitor's lock; without a handler the report goes to stderr.

#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "transport/events.hpp"
#include "transport/qos.hpp"

namespace teleop::transport {

// Counters of one participant; all 0 without DDS Security (or on a backend that cannot tell).
struct PeerAuthentication {
  std::int32_t discovered = 0;     // remote participants seen by discovery
  std::int32_t authenticated = 0;  // of them, authenticated (also after being reported late)
  std::int32_t failed = 0;         // refused, or not authenticated within the timeout
};

// A discovered peer as the backend describes it. `id` is unique per remote participant (its
// GUID as text); `hint` is appended to the report (e.g. a known vendor limitation).
struct PeerIdentity {
  std::string id;
  std::string description;  // e.g. "'vehicle-1' (Eclipse Cyclone DDS, 01.10.f9.77...)"
  std::string hint;
};

class AuthenticationWatch {
 public:
  explicit AuthenticationWatch(Nanos timeout);

  // refused() and expire() return the failures to report: at most one per peer id, ever.
  void discovered(const PeerIdentity& peer, Nanos now);
  void authenticated(const std::string& id);
  std::optional<Event> refused(const std::string& id, Nanos now);
  void removed(const std::string& id);
  std::vector<Event> expire(Nanos now);

  // Earliest time expire() has something to report; nullopt when nothing is pending.
  std::optional<Nanos> next_deadline() const;
  const PeerAuthentication& counts() const { return counts_; }

 private:
  struct Pending {
    PeerIdentity peer;
    Nanos discovered_at;
  };
  Event failure(const Pending& p, const std::string& what);

  Nanos timeout_;
  std::map<std::string, Pending> pending_;
  std::set<std::string> reported_;  // ids already counted as failed (a rediscovery is not new)
  std::map<std::string, bool> known_;  // ids counted as discovered -> counted as authenticated
  PeerAuthentication counts_;
};

class AuthenticationMonitor {
 public:
  AuthenticationMonitor(Nanos timeout, EventHandler handler);
  ~AuthenticationMonitor();
  AuthenticationMonitor(const AuthenticationMonitor&) = delete;
  AuthenticationMonitor& operator=(const AuthenticationMonitor&) = delete;

  void discovered(const PeerIdentity& peer);
  void authenticated(const std::string& id);
  void refused(const std::string& id);
  void removed(const std::string& id);
  PeerAuthentication counts() const;

 private:
  void run();
  void report(const Event& e) const;

  EventHandler handler_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  AuthenticationWatch watch_;
  bool stop_ = false;
  std::thread timer_;  // last: starts once everything above exists
};

}  // namespace teleop::transport
