// A secure Fast DDS participant reports a peer that it discovered but that never
// authenticates, within a few seconds, instead of a silent never-match (docs/security.md).
//
// In this process: a Fast DDS participant with station-1's identity. In a child process:
// teleop-linkcheck --role pong (it answers until stopped) with vehicle-1's identity, on Cyclone (station-1 has the lower GUID prefix,
// so Fast DDS initiates with DH and Cyclone drops the request: the pair never authenticates)
// or on Fast DDS (the positive control: it authenticates, nothing is reported).
// Domains 49-50.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>

#include "config/dds_config.hpp"
#include "harness.hpp"
#include "security_support.hpp"
#include "transport/transport.hpp"

namespace teleop::security_test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

transport::ParticipantConfig station_participant(unsigned domain) {
  const auto& cred = credentials();
  const std::string path = cred.work_dir + "/report_station_" + std::to_string(domain) + ".yaml";
  integration::write_text(path, peer_config("fastdds", domain, "station-1",
                                            security_section(cred.trusted_dir, "station-1")));
  const auto root = config::Map::load_file(path);
  auto pc = config::load_participant(root.child("dds"));
  root.finish();
  return pc;
}

std::unique_ptr<testing::ChildProcess> start_vehicle_peer(const std::string& vendor, unsigned domain) {
  const auto& cred = credentials();
  const std::string base = cred.work_dir + "/report_vehicle_" + vendor;
  integration::write_text(base + ".yaml", peer_config(vendor, domain, "vehicle-1",
                                                      security_section(cred.trusted_dir, "vehicle-1")));
  return std::make_unique<testing::ChildProcess>(
      testing::binary_path("services/linkcheck/teleop-linkcheck"),
      std::vector<std::string>{"--config", base + ".yaml", "--role", "pong", "--id", "1"},
      base + ".out");
}

int stop(testing::ChildProcess& peer) {
  peer.signal(SIGINT);
  return peer.wait(10s);
}

// Events from the participant's handler (a Fast DDS or timer thread), with their arrival time.
struct Reports {
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<std::pair<transport::Event, Clock::time_point>> events;

  transport::EventHandler handler() {
    return [this](const transport::Event& e) {
      std::lock_guard<std::mutex> lock(mutex);
      events.emplace_back(e, Clock::now());
      arrived.notify_all();
    };
  }
};

TEST(SecureAuthenticationReport, CyclonePeerThatNeverAuthenticatesIsReported) {
  Reports reports;
  const auto pc = station_participant(49);
  const auto start = Clock::now();
  auto participant = transport::make_participant(pc, reports.handler());
  auto peer = start_vehicle_peer("cyclonedds", 49);
  {
    std::unique_lock<std::mutex> lock(reports.mutex);
    ASSERT_TRUE(reports.arrived.wait_for(lock, 20s, [&] { return !reports.events.empty(); }))
        << "no authentication failure reported; counters: discovered="
        << participant->peer_authentication().discovered;
  }
  const auto& [event, at] = reports.events.front();
  const double after_s = std::chrono::duration<double>(at - start).count();
  std::printf("[figures] Cyclone peer reported as not authenticated %.2f s after the participant "
              "was created (timeout %.1f s)\n",
              after_s, std::chrono::duration<double>(pc.security.authentication_timeout).count());
  EXPECT_EQ(event.kind, transport::EventKind::kPeerAuthenticationFailed);
  // teleop-linkcheck names its participant "linkcheck".
  EXPECT_NE(event.detail.find("peer 'linkcheck' (Eclipse Cyclone DDS"), std::string::npos) << event.detail;
  EXPECT_NE(event.detail.find("still not authenticated"), std::string::npos) << event.detail;
  EXPECT_NE(event.detail.find("known limitation"), std::string::npos) << event.detail;
  // Never before the timeout; at most 2 s later: the peer process starting and being
  // discovered on a loaded 2-core machine (measured: well under 1 s), plus the timer's wake-up.
  EXPECT_GE(at - start, pc.security.authentication_timeout);
  EXPECT_LE(at - start, pc.security.authentication_timeout + 2s);
  EXPECT_EQ(stop(*peer), 0) << peer->output();
  const auto counts = participant->peer_authentication();
  EXPECT_EQ(counts.discovered, 1);
  EXPECT_EQ(counts.authenticated, 0);
  EXPECT_EQ(counts.failed, 1);
  // The Cyclone side of the same handshake logs why it dropped the request.
  EXPECT_NE(peer->output().find("Begin handshake reply failed: Failed to convert octet sequence to ASN1 integer"),
            std::string::npos)
      << peer->output();
}

// Positive control: the same participant and identities with the peer on Fast DDS
// authenticate, and nothing is reported in the window in which the Cyclone peer was.
TEST(SecureAuthenticationReport, FastDdsPeerAuthenticatesAndIsNotReported) {
  Reports reports;
  const auto pc = station_participant(50);
  auto participant = transport::make_participant(pc, reports.handler());
  auto peer = start_vehicle_peer("fastdds", 50);
  {
    std::unique_lock<std::mutex> lock(reports.mutex);
    EXPECT_FALSE(reports.arrived.wait_for(lock, pc.security.authentication_timeout + 2s,
                                          [&] { return !reports.events.empty(); }))
        << reports.events.front().first.detail;
  }
  const auto counts = participant->peer_authentication();
  EXPECT_EQ(counts.discovered, 1);
  EXPECT_EQ(counts.authenticated, 1);
  EXPECT_EQ(counts.failed, 0);
  EXPECT_EQ(stop(*peer), 0) << peer->output();
}

}  // namespace
}  // namespace teleop::security_test
