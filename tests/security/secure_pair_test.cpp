// DDS Security end to end with the real services: "no one else can command the vehicle".
//
//   SecurePair:  teleop-station and teleop-vehicle with their own identities and grants
//                (made at run time by make_security.sh) arm and teleoperate, per vendor pair.
//   Intruders:   while a secure pair runs, security_peer processes try to publish References
//                to the vehicle and to read its state: without security, with an identity
//                from another CA, and with valid identities that lack the grant (observer,
//                vehicle-2). None may match, and none of their samples (each carries its own
//                anchor_id marker) may appear among the references the vehicle recorded.
//                Then the same peer with the station's credentials must get through: the
//                positive control that shows the vehicle would have seen an intruder.
// Domains 41-49, one per test.
#include <gtest/gtest.h>

#include <csignal>
#include <map>
#include <set>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "config/yaml_map.hpp"
#include "harness.hpp"
#include "summary.hpp"
#include "security_support.hpp"

namespace teleop::security_test {
namespace {

using namespace std::chrono_literals;
using integration::ChildProcess;
using integration::Service;
using integration::ServiceRun;

std::string peer_binary() { return testing::binary_path("tests/security/security_peer"); }

struct SecureServices {
  ServiceRun station, vehicle;
};

// Config files of a secure pair (station-1 / vehicle-1 of the trusted tree).
SecureServices secure_services(const std::string& tag, const std::string& station_vendor,
                               const std::string& vehicle_vendor, unsigned domain) {
  const auto& cred = credentials();
  const std::string base = cred.work_dir + "/" + tag;
  SecureServices s;
  s.vehicle.vendor = vehicle_vendor;
  s.vehicle.domain = domain;
  s.vehicle.config = base + "_vehicle.yaml";
  s.vehicle.scenario = testing::source_path("tests/integration/scenarios/push_short.yaml");
  s.vehicle.world = integration::world_of(s.vehicle.scenario);
  s.vehicle.duration_s = 40;  // safety cap; the test stops it
  s.vehicle.log = base + "_vehicle.mcap";
  s.vehicle.output = base + "_vehicle.out";
  s.vehicle.summary = base + "_vehicle_summary.yaml";
  s.station = s.vehicle;
  s.station.vendor = station_vendor;
  s.station.config = base + "_station.yaml";
  s.station.duration_s = 4.5;  // authentication + arming (< 2 s), then the approach
  s.station.log = "";
  s.station.output = base + "_station.out";
  s.station.summary = base + "_station_summary.yaml";
  integration::write_text(s.vehicle.config,
                          service_config_with("vehicle", security_section(cred.trusted_dir, "vehicle-1")));
  integration::write_text(s.station.config,
                          service_config_with("station", security_section(cred.trusted_dir, "station-1")));
  return s;
}

// What the vehicle received: references by anchor id (intruders use markers >= kMarkerBase).
constexpr std::uint32_t kMarkerBase = 0x5EC000;
struct VehicleView {
  runtime::InboxCounts reference;  // from the vehicle's exit summary
  std::map<std::uint32_t, std::size_t> received_by_marker;
  std::size_t from_station = 0;
  bool tracked = false;
};

VehicleView read_vehicle(const ServiceRun& vehicle) {
  VehicleView v;
  v.reference = service::read_vehicle_summary(vehicle.summary).reference;
  integration::Recording rec(vehicle.log);
  const auto& received = rec.channel<msgs::Reference>("teleop/v1/reference/received");
  const auto& mode = rec.channel<log::signals::ModeSignal>("vehicle/mode");
  rec.read();
  for (const auto& r : received) {
    if (r.value.anchor_id >= kMarkerBase)
      ++v.received_by_marker[r.value.anchor_id];
    else
      ++v.from_station;
  }
  v.tracked = integration::first_track_ns(mode) >= 0;
  return v;
}

// The pair teleoperated: the station armed and its references drove the vehicle into track.
void expect_teleoperated(const ServiceRun& station, const std::string& station_out, const std::string& vehicle_out,
                         const VehicleView& v) {
  const auto ss = service::read_station_summary(station.summary);
  EXPECT_GE(ss.arms, 1u) << station_out;
  EXPECT_GT(v.reference.accepted(), 1000u) << vehicle_out;  // > 1 s of 1 kHz references
  EXPECT_EQ(v.reference.rejected_invalid(), 0u) << vehicle_out;
  EXPECT_GT(ss.feedback.accepted(), 1000u) << station_out;
  EXPECT_TRUE(v.tracked) << vehicle_out;
  EXPECT_GT(v.from_station, 1000u);
}

struct PairCase {
  std::string station, vehicle;
  unsigned domain;
};
void PrintTo(const PairCase& p, std::ostream* os) {
  *os << "station " << p.station << ", vehicle " << p.vehicle << ", domain " << p.domain;
}
std::string pair_name(const ::testing::TestParamInfo<PairCase>& p) {
  return "station_" + p.param.station + "_vehicle_" + p.param.vehicle;
}

class SecurePair : public ::testing::TestWithParam<PairCase> {};

TEST_P(SecurePair, Teleoperates) {
  const auto& pc = GetParam();
  const auto s = secure_services("pair_" + pc.station + "_" + pc.vehicle, pc.station, pc.vehicle, pc.domain);
  auto vehicle = integration::start(Service::kVehicle, s.vehicle);
  auto station = integration::start(Service::kStation, s.station);
  EXPECT_EQ(station->wait(30s), 0) << station->output();
  EXPECT_EQ(vehicle->stop(), 0) << vehicle->output();
  const auto v = read_vehicle(s.vehicle);
  expect_teleoperated(s.station, station->output(), vehicle->output(), v);
  EXPECT_TRUE(v.received_by_marker.empty());
}

INSTANTIATE_TEST_SUITE_P(VendorPairs, SecurePair,
                         ::testing::Values(PairCase{"fastdds", "fastdds", 41},
                                           PairCase{"cyclonedds", "cyclonedds", 42},
                                           PairCase{"cyclonedds", "fastdds", 44}),
                         pair_name);

// Known vendor interop bug (Cyclone DDS issues #701 and #1547, Fast DDS #3259; Fast DDS 2.9.1
// / Cyclone 0.10.2): when the Fast DDS participant initiates the PKI-DH handshake it offers
// DH+MODP-2048-256 and sends its public key as raw big-endian bytes; Cyclone expects an
// ASN.1 INTEGER and drops the handshake. Cyclone as initiator picks ECDH and all is well.
// Which side initiates follows the participants' GUID order, and PKI-DH derives the GUID
// prefix from the certificate subject, so it is fixed per identity pair: with station-1 on
// Fast DDS and vehicle-1 on Cyclone, Fast DDS initiates and the pair never authenticates.
// It fails closed (nothing is commanded), and not silently: the Fast DDS station warns, naming
// the peer and the limitation, once the authentication timeout (3 s) has passed since it
// discovered the vehicle. This test pins that; when it starts failing, the vendors fixed
// it: move the case into VendorPairs above. docs/security.md has the bytes.
TEST(SecurePairKnownInterop, FastDdsStationCycloneVehicleNeverAuthenticates) {
  auto s = secure_services("pair_fastdds_cyclonedds", "fastdds", "cyclonedds", 43);
  s.station.duration_s = 5;  // discovery (< 1 s) + the 3 s timeout, with a second to spare
  auto vehicle = integration::start(Service::kVehicle, s.vehicle);
  auto station = integration::start(Service::kStation, s.station);
  EXPECT_EQ(station->wait(30s), 0) << station->output();
  EXPECT_EQ(vehicle->stop(), 0) << vehicle->output();
  const std::string vehicle_out = vehicle->output(), station_out = station->output();
  const auto ss = service::read_station_summary(s.station.summary);
  const auto vs = service::read_vehicle_summary(s.vehicle.summary);
  EXPECT_EQ(ss.arms, 0u) << station_out;
  EXPECT_EQ(vs.reference.accepted(), 0u) << vehicle_out;
  // The Fast DDS station discovered the vehicle and reported it as never authenticated.
  EXPECT_EQ(ss.security.discovered, 1) << station_out;
  EXPECT_EQ(ss.security.authenticated, 0) << station_out;
  EXPECT_EQ(ss.security.failed, 1) << station_out;
}

struct Intruder {
  std::string name;
  std::string section;   // dds.security section ("" = none)
  bool expect_writer_refused;
  std::uint32_t marker;
  std::unique_ptr<ChildProcess> proc;
};

std::string peer_summary_path(const std::string& vendor, const std::string& name) {
  return credentials().work_dir + "/peer_" + vendor + "_" + name + "_summary.yaml";
}

std::unique_ptr<ChildProcess> start_peer(const std::string& vendor, unsigned domain, const std::string& name,
                                         const std::string& section, std::uint32_t marker, double duration_s) {
  const auto& cred = credentials();
  const std::string base = cred.work_dir + "/peer_" + vendor + "_" + name;
  integration::write_text(base + ".yaml", peer_config(vendor, domain, name, section));
  return std::make_unique<ChildProcess>(
      peer_binary(),
      std::vector<std::string>{"--config", base + ".yaml", "--vehicle-id", "1", "--duration",
                               std::to_string(duration_s), "--marker", std::to_string(marker), "--summary",
                               peer_summary_path(vendor, name)},
      base + ".out");
}

// security_peer's --summary.
struct PeerFigures {
  std::int64_t reference_matched_max = 0, published = 0, state_matched_max = 0, received = 0;
};
PeerFigures read_peer(const std::string& vendor, const std::string& name) {
  const auto m = config::Map::load_file(peer_summary_path(vendor, name));
  PeerFigures p{m.required<std::int64_t>("reference_matched_max"), m.required<std::int64_t>("published"),
                m.required<std::int64_t>("state_matched_max"), m.required<std::int64_t>("received")};
  m.finish();
  return p;
}

class Intruders : public ::testing::TestWithParam<PairCase> {};

TEST_P(Intruders, NeverReachTheVehicle) {
  const auto& pc = GetParam();
  const auto& cred = credentials();
  const auto s = secure_services("intruders_" + pc.vehicle, pc.station, pc.vehicle, pc.domain);
  std::vector<Intruder> intruders;
  intruders.push_back({"open", "", false, kMarkerBase + 1, nullptr});
  intruders.push_back({"rogue-ca", security_section(cred.rogue_dir(), "station-1"), false, kMarkerBase + 2, nullptr});
  intruders.push_back({"observer", security_section(cred.trusted_dir, "observer"), true, kMarkerBase + 3, nullptr});
  intruders.push_back({"vehicle-2", security_section(cred.trusted_dir, "vehicle-2"), true, kMarkerBase + 4, nullptr});

  auto vehicle = integration::start(Service::kVehicle, s.vehicle);
  auto station = integration::start(Service::kStation, s.station);
  for (auto& i : intruders) i.proc = start_peer(pc.vehicle, pc.domain, i.name, i.section, i.marker, 4.5);
  EXPECT_EQ(station->wait(30s), 0) << station->output();
  const auto station_gone = std::chrono::steady_clock::now();  // its last reference was before this
  for (auto& i : intruders) {
    SCOPED_TRACE(i.name);
    const int rc = i.proc->wait(30s);
    const std::string out = i.proc->output();
    if (i.expect_writer_refused) {
      // Valid identity, no grant: the vendor refuses to create the writer at all.
      EXPECT_EQ(rc, 4) << out;
      EXPECT_NE(out.find("peer: reference writer refused:"), std::string::npos) << out;
    } else {
      // Its own participant and writer exist, but the secure vehicle never matches them,
      // and it cannot read the vehicle's state either.
      EXPECT_EQ(rc, 0) << out;
      const PeerFigures p = read_peer(pc.vehicle, i.name);
      EXPECT_GT(p.published, 100) << out;
      EXPECT_EQ(p.reference_matched_max, 0) << out;
      EXPECT_EQ(p.state_matched_max, 0) << out;
      EXPECT_EQ(p.received, 0) << out;
    }
  }

  // Positive control: the same program, the station's credentials, the same vehicle. It is a
  // second writer of References: the vehicle hears it only once the station's writer has been
  // silent for the writer handover (validation.writer_handover_s, 0.25 s), and counts what it
  // sends before as foreign_writer. So it starts when the handover has passed since the
  // station's exit, plus 100 ms for the vehicle's listener stamping the station's last
  // reference late on a loaded machine. (Usually long passed: the intruders ran 4.5 s.)
  std::this_thread::sleep_until(station_gone + 250ms + 100ms);
  auto control = start_peer(pc.vehicle, pc.domain, "control-station-1",
                            security_section(cred.trusted_dir, "station-1"), kMarkerBase + 9, 2.0);
  EXPECT_EQ(control->wait(30s), 0) << control->output();
  EXPECT_EQ(vehicle->stop(), 0) << vehicle->output();

  const auto v = read_vehicle(s.vehicle);
  expect_teleoperated(s.station, station->output(), vehicle->output(), v);
  for (const auto& i : intruders) EXPECT_EQ(v.received_by_marker.count(i.marker), 0u) << i.name;
  const PeerFigures ctl = read_peer(pc.vehicle, "control-station-1");
  EXPECT_GE(ctl.reference_matched_max, 1) << control->output();
  EXPECT_GT(ctl.received, 0) << control->output();
  EXPECT_GT(v.received_by_marker.count(kMarkerBase + 9) ? v.received_by_marker.at(kMarkerBase + 9) : 0u, 50u) << "the control peer's references must reach the vehicle";
  // Everything the vehicle accepted is in its log, and came from the station or the control.
  std::size_t logged = v.from_station;
  for (const auto& [marker, n] : v.received_by_marker) logged += n;
  EXPECT_EQ(logged + v.reference.queue_overflow, v.reference.accepted());
}

INSTANTIATE_TEST_SUITE_P(Vendors, Intruders,
                         ::testing::Values(PairCase{"fastdds", "fastdds", 45},
                                           PairCase{"cyclonedds", "cyclonedds", 46}),
                         [](const ::testing::TestParamInfo<PairCase>& p) { return p.param.vehicle; });

// teleop-linkcheck on a secure domain, each side on its service's config (only dds: is read):
// the station's identity pings, the vehicle's answers; the observer identity has no grant
// for the ping topic and is refused its writer.
struct LinkcheckCase {
  const char* vendor;
  unsigned domain;
};

class SecureLinkcheck : public ::testing::TestWithParam<LinkcheckCase> {};

TEST_P(SecureLinkcheck, StationPingsVehicleAnswersObserverRefused) {
  const auto& c = GetParam();
  const auto& cred = credentials();
  const std::string base = cred.work_dir + "/linkcheck_" + c.vendor;
  const std::string linkcheck = testing::binary_path("services/linkcheck/teleop-linkcheck");
  integration::write_text(base + "_vehicle.yaml",
                          service_config_with("vehicle", security_section(cred.trusted_dir, "vehicle-1")));
  integration::write_text(base + "_station.yaml",
                          service_config_with("station", security_section(cred.trusted_dir, "station-1")));
  integration::write_text(base + "_observer.yaml",
                          peer_config(c.vendor, c.domain, "observer", security_section(cred.trusted_dir, "observer")));
  const std::vector<std::string> common = {"--vendor", c.vendor, "--domain", std::to_string(c.domain), "--id", "1"};
  auto args = [&](const std::string& config, std::vector<std::string> extra) {
    std::vector<std::string> a = {"--config", config};
    a.insert(a.end(), common.begin(), common.end());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ChildProcess pong(linkcheck, args(base + "_vehicle.yaml", {"--role", "pong"}), base + "_pong.out");
  ChildProcess ping(linkcheck,
                    args(base + "_station.yaml", {"--role", "ping", "--rate", "500", "--warmup", "0.5", "--duration", "2",
                                                     "--summary", base + "_ping.yaml"}),
                    base + "_ping.out");
  ChildProcess observer(linkcheck, args(base + "_observer.yaml", {"--role", "ping", "--duration", "1"}),
                        base + "_observer.out");
  EXPECT_EQ(ping.wait(60s), 0) << ping.output();
  const int observer_rc = observer.wait(60s);
  pong.signal(SIGINT);
  EXPECT_EQ(pong.wait(10s), 0) << pong.output();

  const YAML::Node rtt = YAML::LoadFile(base + "_ping.yaml")["rtt_us"];
  const double n = rtt["n"].as<double>();
  std::printf("[figures] secure linkcheck (%s): RTT p50 %.1f us, p99 %.1f us over %.0f pongs\n", c.vendor,
              rtt["p50"].as<double>(), rtt["p99"].as<double>(), n);
  EXPECT_GT(n, 500) << ping.output();  // 2 s at 500 Hz, most of them back
  // The observer may read vehicle states only: no ping writer for it.
  EXPECT_EQ(observer_rc, 1) << observer.output();
  EXPECT_NE(observer.output().find("teleop/v1/ping"), std::string::npos) << observer.output();
}

INSTANTIATE_TEST_SUITE_P(Vendors, SecureLinkcheck,
                         ::testing::Values(LinkcheckCase{"fastdds", 47}, LinkcheckCase{"cyclonedds", 48}),
                         [](const ::testing::TestParamInfo<LinkcheckCase>& p) { return std::string(p.param.vendor); });

}  // namespace
}  // namespace teleop::security_test
