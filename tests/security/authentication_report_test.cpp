// A secure Fast DDS participant reports a peer that it discovered but that never
// authenticates, within a few seconds, instead of a silent never-match (docs/security.md).
//
// In this process: a Fast DDS participant with one identity. In a child process: a Cyclone
// teleop-linkcheck with the other identity of the same vehicle (pong for vehicle-<id>, which
// answers until stopped; ping for station-<id>, which waits up to 30 s for a match). The
// participant with the lower GUID prefix initiates the handshake; the pair authenticates only
// when that is the Cyclone side. make_security.sh predicts it from the certificates
// (mixed_vendors.txt: "cyclonedds must hold <identity>"), and each case checks it:
//   station-1 on Fast DDS, vehicle-1 on Cyclone: Fast DDS initiates, reported (the pinned pair)
//   vehicle-2 on Fast DDS, station-2 on Cyclone: the same with roles swapped, reported
//   station-2 on Fast DDS, vehicle-2 on Cyclone: Cyclone initiates, authenticated, nothing
//                                                reported (the positive control)
// Domains 49-51.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <sstream>

#include "config/dds_config.hpp"
#include "harness.hpp"
#include "security_support.hpp"
#include "transport/transport.hpp"
#include "wait.hpp"

namespace teleop::security_test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct ReportCase {
  std::string fastdds_identity, cyclonedds_identity;
  unsigned vehicle_id, domain;
};
void PrintTo(const ReportCase& c, std::ostream* os) {
  *os << c.fastdds_identity << " on fastdds, " << c.cyclonedds_identity << " on cyclonedds";
}

transport::ParticipantConfig fastdds_participant(const ReportCase& c) {
  const auto& cred = credentials();
  const std::string path = cred.work_dir + "/report_" + c.fastdds_identity + ".yaml";
  integration::write_text(path, peer_config("fastdds", c.domain, c.fastdds_identity,
                                            security_section(cred.trusted_dir, c.fastdds_identity)));
  const auto root = config::Map::load_file(path);
  auto pc = config::load_participant(root.child("dds"));
  root.finish();
  return pc;
}

std::unique_ptr<testing::ChildProcess> start_cyclone_peer(const ReportCase& c) {
  const auto& cred = credentials();
  const std::string base = cred.work_dir + "/report_" + c.cyclonedds_identity;
  integration::write_text(base + ".yaml",
                          peer_config("cyclonedds", c.domain, c.cyclonedds_identity,
                                      security_section(cred.trusted_dir, c.cyclonedds_identity)));
  const bool vehicle = c.cyclonedds_identity.rfind("vehicle-", 0) == 0;
  std::vector<std::string> args = {"--config", base + ".yaml", "--id", std::to_string(c.vehicle_id)};
  if (vehicle) {
    args.insert(args.end(), {"--role", "pong"});
  } else {
    args.insert(args.end(), {"--role", "ping", "--warmup", "0", "--duration", "1"});
  }
  return std::make_unique<testing::ChildProcess>(testing::binary_path("services/linkcheck/teleop-linkcheck"),
                                                 args, base + ".out");
}

// make_security.sh's prediction for this vehicle: the identity Cyclone must hold.
std::string cyclone_must_hold(unsigned vehicle_id) {
  std::istringstream in(integration::read_text(credentials().trusted_dir + "/mixed_vendors.txt"));
  const std::string prefix = "vehicle " + std::to_string(vehicle_id) + ": ";
  const std::string marker = "cyclonedds must hold ";
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0 && line.find(marker) != std::string::npos)
      return line.substr(line.find(marker) + marker.size());
  return "";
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
  // Waits up to `timeout` for the first report; true if one came.
  bool wait(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex);
    return arrived.wait_for(lock, timeout, [&] { return !events.empty(); });
  }
};

class SecureAuthenticationReport : public ::testing::TestWithParam<ReportCase> {};

TEST_P(SecureAuthenticationReport, ReportedExactlyWhenFastDdsInitiates) {
  const auto& c = GetParam();
  const std::string must_hold = cyclone_must_hold(c.vehicle_id);
  ASSERT_FALSE(must_hold.empty()) << "no prediction for vehicle " << c.vehicle_id << " in mixed_vendors.txt";
  // Fast DDS holds the identity that initiates: the pair cannot authenticate.
  const bool fails = must_hold == c.fastdds_identity;

  Reports reports;
  const auto pc = fastdds_participant(c);
  auto participant = transport::make_participant(pc, reports.handler());
  // The timeout runs from the peer's discovery, which cannot happen before the peer process
  // exists: the lower bound counts from its creation, the upper one from the discovery seen here.
  const auto spawned = Clock::now();
  auto peer = start_cyclone_peer(c);
  const bool discovered = testing::wait_until([&] { return participant->peer_authentication().discovered >= 1; },
                                              testing::kDiscoveryBound);
  const auto seen = Clock::now();
  ASSERT_TRUE(discovered) << "the Cyclone peer was not discovered within the discovery bound\n" << peer->output();
  // At most 2 s after the timeout: the vendor timer's wake-up, on a loaded 2-core machine.
  const auto window = pc.security.authentication_timeout + 2s;
  const bool reported = reports.wait(window - std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - seen));
  peer->signal(SIGINT);
  peer->wait(10s);
  const auto counts = participant->peer_authentication();
  EXPECT_EQ(counts.discovered, 1);
  if (!fails) {
    EXPECT_FALSE(reported) << reports.events.front().first.detail;
    EXPECT_EQ(counts.authenticated, 1);
    EXPECT_EQ(counts.failed, 0);
    return;
  }
  ASSERT_TRUE(reported) << "no authentication failure reported within " << std::chrono::duration<double>(window).count()
                        << " s of the peer's discovery";
  const auto& [event, at] = reports.events.front();
  std::printf("[figures] %s: Cyclone peer reported as not authenticated %.2f s after it was discovered "
              "(seen here %.2f s after its process was created; timeout %.1f s)\n",
              c.fastdds_identity.c_str(), std::chrono::duration<double>(at - seen).count(),
              std::chrono::duration<double>(seen - spawned).count(),
              std::chrono::duration<double>(pc.security.authentication_timeout).count());
  EXPECT_EQ(event.kind, transport::EventKind::kPeerAuthenticationFailed);
  // Our own report's wording (peer_authentication.cpp), not the vendor's: teleop-linkcheck
  // names its participant "linkcheck".
  EXPECT_NE(event.detail.find("peer 'linkcheck' (Eclipse Cyclone DDS"), std::string::npos) << event.detail;
  EXPECT_NE(event.detail.find("still not authenticated"), std::string::npos) << event.detail;
  EXPECT_GE(at - spawned, pc.security.authentication_timeout) << "reported before the timeout";
  EXPECT_LE(at - seen, window);
  EXPECT_EQ(counts.authenticated, 0);
  EXPECT_EQ(counts.failed, 1);
}

INSTANTIATE_TEST_SUITE_P(MixedPairs, SecureAuthenticationReport,
                         ::testing::Values(ReportCase{"station-1", "vehicle-1", 1, 49},
                                           ReportCase{"vehicle-2", "station-2", 2, 50},
                                           ReportCase{"station-2", "vehicle-2", 2, 51}),
                         [](const ::testing::TestParamInfo<ReportCase>& p) {
                           std::string n = "fastdds_" + p.param.fastdds_identity;
                           for (auto& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace teleop::security_test
