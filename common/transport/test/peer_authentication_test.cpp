// AuthenticationWatch: the bookkeeping behind Participant::peer_authentication(), on explicit
// time. The real callbacks (Fast DDS against a Cyclone peer that never authenticates, and the
// Fast DDS positive control) are tested in tests/security (SecureAuthenticationReport).
#include "transport/peer_authentication.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace teleop::transport {
namespace {

using namespace std::chrono_literals;

constexpr Nanos kTimeout = 3s;
const PeerIdentity kVehicle{"01.0f.aa", "'vehicle-1' (Eclipse Cyclone DDS, 01.0f.aa)", "see docs"};
const PeerIdentity kOther{"01.0f.bb", "'other' (eProsima Fast DDS, 01.0f.bb)", ""};

// One row per sequence of callbacks: what is reported, and the counters afterwards.
struct Case {
  const char* name;
  bool authenticate_at_1s;  // authenticated() 1 s after discovery
  bool refuse_at_1s;        // refused() 1 s after discovery
  bool remove_at_1s;        // removed() 1 s after discovery (left before authenticating)
  std::size_t reported;     // failures reported by refused() + expire() up to 10 s
  PeerAuthentication counts;
};

TEST(AuthenticationWatch, CaseTable) {
  const Case cases[] = {
      {"authenticated in time: nothing reported", true, false, false, 0, {1, 1, 0}},
      {"refused: reported at once", false, true, false, 1, {1, 0, 1}},
      {"left before authenticating: not a failure", false, false, true, 0, {1, 0, 0}},
      {"never authenticated: reported at the timeout", false, false, false, 1, {1, 0, 1}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    AuthenticationWatch w(kTimeout);
    w.discovered(kVehicle, 0s);
    std::size_t reported = 0;
    if (c.authenticate_at_1s) w.authenticated(kVehicle.id);
    if (c.refuse_at_1s && w.refused(kVehicle.id, 1s)) ++reported;
    if (c.remove_at_1s) w.removed(kVehicle.id);
    for (Nanos t = 1s; t <= 10s; t += 100ms) reported += w.expire(t).size();
    EXPECT_EQ(reported, c.reported);
    EXPECT_EQ(w.counts().discovered, c.counts.discovered);
    EXPECT_EQ(w.counts().authenticated, c.counts.authenticated);
    EXPECT_EQ(w.counts().failed, c.counts.failed);
    EXPECT_FALSE(w.next_deadline().has_value());  // nothing left pending
  }
}

TEST(AuthenticationWatch, ReportsAtTheTimeoutNotBefore) {
  AuthenticationWatch w(kTimeout);
  w.discovered(kVehicle, 10s);
  ASSERT_TRUE(w.next_deadline().has_value());
  EXPECT_EQ(*w.next_deadline(), 13s);
  EXPECT_TRUE(w.expire(13s - 1ns).empty());
  const auto due = w.expire(13s);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].kind, EventKind::kPeerAuthenticationFailed);
  EXPECT_EQ(due[0].total_count, 1);
  EXPECT_EQ(due[0].total_count_change, 1);
  EXPECT_TRUE(due[0].topic.empty());
  // The report names the peer, says what happened and carries the backend's hint.
  EXPECT_NE(due[0].detail.find("'vehicle-1' (Eclipse Cyclone DDS, 01.0f.aa)"), std::string::npos)
      << due[0].detail;
  EXPECT_NE(due[0].detail.find("still not authenticated (timeout 3.0 s)"), std::string::npos)
      << due[0].detail;
  EXPECT_NE(due[0].detail.find("(see docs)"), std::string::npos) << due[0].detail;
}

TEST(AuthenticationWatch, EarliestDeadlineFirstAndEachPeerOnce) {
  AuthenticationWatch w(kTimeout);
  w.discovered(kVehicle, 2s);
  w.discovered(kOther, 1s);
  EXPECT_EQ(*w.next_deadline(), 4s);
  auto due = w.expire(4s);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_NE(due[0].detail.find("'other'"), std::string::npos);
  EXPECT_EQ(*w.next_deadline(), 5s);
  // Rediscovered after its report (e.g. its lease expired and it came back): not counted or
  // reported again, and it does not count as a second discovered peer.
  w.discovered(kOther, 6s);
  due = w.expire(20s);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_NE(due[0].detail.find("'vehicle-1'"), std::string::npos);
  EXPECT_EQ(w.counts().failed, 2);
  EXPECT_EQ(w.counts().discovered, 2);
  // A late authentication still counts (the summary shows both), once per peer.
  w.authenticated(kVehicle.id);
  w.authenticated(kVehicle.id);
  EXPECT_EQ(w.counts().authenticated, 1);
  EXPECT_EQ(w.counts().failed, 2);
}

TEST(AuthenticationWatch, CallbacksForUnknownPeersChangeNothing) {
  AuthenticationWatch w(kTimeout);
  w.authenticated("nobody");
  w.removed("nobody");
  EXPECT_FALSE(w.refused("nobody", 1s).has_value());
  EXPECT_EQ(w.counts().discovered + w.counts().authenticated + w.counts().failed, 0);
}

// The monitor's timer thread reports a pending peer on its own, to the handler, at the
// timeout; the destructor stops the thread without waiting for further deadlines.
TEST(AuthenticationMonitor, TimerThreadReportsAtTheTimeout) {
  std::mutex m;
  std::condition_variable cv;
  std::vector<Event> got;
  std::chrono::steady_clock::time_point reported_at;
  AuthenticationMonitor monitor(200ms, [&](const Event& e) {
    std::lock_guard<std::mutex> lock(m);
    got.push_back(e);
    reported_at = std::chrono::steady_clock::now();
    cv.notify_all();
  });
  const auto start = std::chrono::steady_clock::now();
  monitor.discovered(kVehicle);
  std::unique_lock<std::mutex> lock(m);
  ASSERT_TRUE(cv.wait_for(lock, 5s, [&] { return !got.empty(); }));
  EXPECT_GE(reported_at - start, 200ms);
  EXPECT_EQ(monitor.counts().failed, 1);
  monitor.discovered(kOther);  // still pending when the monitor is destroyed
}

}  // namespace
}  // namespace teleop::transport
