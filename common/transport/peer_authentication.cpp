#include "transport/peer_authentication.hpp"

#include <cstdio>
#include <exception>

namespace teleop::transport {
namespace {

std::string seconds_text(Nanos d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", std::chrono::duration<double>(d).count());
  return buf;
}

Nanos steady_now() {
  return std::chrono::duration_cast<Nanos>(std::chrono::steady_clock::now().time_since_epoch());
}

}  // namespace

AuthenticationWatch::AuthenticationWatch(Nanos timeout) : timeout_(timeout) {}

void AuthenticationWatch::discovered(const PeerIdentity& peer, Nanos now) {
  if (known_.emplace(peer.id, false).second) ++counts_.discovered;
  if (reported_.count(peer.id) == 0) pending_.emplace(peer.id, Pending{peer, now});
}

void AuthenticationWatch::authenticated(const std::string& id) {
  pending_.erase(id);
  const auto it = known_.find(id);
  if (it == known_.end() || it->second) return;
  it->second = true;
  ++counts_.authenticated;
}

std::optional<Event> AuthenticationWatch::refused(const std::string& id, Nanos now) {
  const auto it = pending_.find(id);
  if (it == pending_.end()) return std::nullopt;
  Event e = failure(it->second, "was refused by DDS Security authentication " +
                                    seconds_text(now - it->second.discovered_at) +
                                    " after discovery");
  pending_.erase(it);
  return e;
}

void AuthenticationWatch::removed(const std::string& id) { pending_.erase(id); }

std::vector<Event> AuthenticationWatch::expire(Nanos now) {
  std::vector<Event> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (now - it->second.discovered_at < timeout_) {
      ++it;
      continue;
    }
    out.push_back(failure(it->second, "was discovered " +
                                          seconds_text(now - it->second.discovered_at) +
                                          " ago and is still not authenticated (timeout " +
                                          seconds_text(timeout_) + ")"));
    it = pending_.erase(it);
  }
  return out;
}

std::optional<Nanos> AuthenticationWatch::next_deadline() const {
  std::optional<Nanos> next;
  for (const auto& [id, p] : pending_)
    if (!next || p.discovered_at + timeout_ < *next) next = p.discovered_at + timeout_;
  return next;
}

Event AuthenticationWatch::failure(const Pending& p, const std::string& what) {
  reported_.insert(p.peer.id);
  ++counts_.failed;
  Event e;
  e.kind = EventKind::kPeerAuthenticationFailed;
  e.total_count = counts_.failed;
  e.total_count_change = 1;
  e.detail = "peer " + p.peer.description + " " + what + ": nothing is exchanged with it" +
             (p.peer.hint.empty() ? "" : " (" + p.peer.hint + ")");
  return e;
}

AuthenticationMonitor::AuthenticationMonitor(Nanos timeout, EventHandler handler)
    : handler_(std::move(handler)), watch_(timeout), timer_([this] { run(); }) {}

AuthenticationMonitor::~AuthenticationMonitor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  timer_.join();
}

void AuthenticationMonitor::discovered(const PeerIdentity& peer) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    watch_.discovered(peer, steady_now());
  }
  wake_.notify_all();  // a new, possibly earlier deadline
}

void AuthenticationMonitor::authenticated(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  watch_.authenticated(id);
}

void AuthenticationMonitor::refused(const std::string& id) {
  std::optional<Event> e;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    e = watch_.refused(id, steady_now());
  }
  if (e) report(*e);
}

void AuthenticationMonitor::removed(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  watch_.removed(id);
}

PeerAuthentication AuthenticationMonitor::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return watch_.counts();
}

void AuthenticationMonitor::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    const auto next = watch_.next_deadline();
    if (next)
      wake_.wait_until(lock, std::chrono::steady_clock::time_point(*next));
    else
      wake_.wait(lock);
    if (stop_) break;
    const auto due = watch_.expire(steady_now());
    lock.unlock();
    for (const auto& e : due) report(e);
    lock.lock();
  }
}

void AuthenticationMonitor::report(const Event& e) const {
  if (!handler_) {
    std::fprintf(stderr, "transport: warning: %s\n", e.detail.c_str());
    return;
  }
  try {
    handler_(e);
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "transport: authentication event handler threw: %s\n", ex.what());
  } catch (...) {
    std::fprintf(stderr, "transport: authentication event handler threw\n");
  }
}

}  // namespace teleop::transport
