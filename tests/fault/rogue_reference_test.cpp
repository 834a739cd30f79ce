// A rogue participant on the session's domain (fault_fake_peer --mode rogue-station, a second
// Reference writer beside the legit station) sends valid, non-finite, huge, wrong-vehicle,
// bad-quaternion, stale-sequence and duplicated References whose content would move the
// vehicle 0.5 m and make it race at 1.5 m/s; the valid ones carry the session's own anchor.
// None may be applied: every reference the vehicle accepted is one the legit station sent
// (same sequence, same content), its tracked reference never steps, the session kept its one
// writer, and every rogue sample is counted under its verdict in the vehicle's summary
// (valid content from a second writer: foreign_writer, see safety::WriterSession).
#include <cstdio>
#include <thread>

#include "fault_support.hpp"
#include "summary.hpp"

namespace teleop::fault {
namespace {

using namespace std::chrono_literals;

// "<who>: recording to <path>: N samples, M dropped" at exit -> M (-1 if missing).
double recorder_dropped(const std::string& output) {
  const std::size_t at = output.rfind(" dropped");
  const std::size_t comma = output.rfind("samples, ", at);
  if (at == std::string::npos || comma == std::string::npos) return -1;
  return std::stod(output.substr(comma + 9, at - comma - 9));
}

// The vehicle on one vendor; the legit station and the rogue on the other.
struct RogueCase {
  const char* name;
  const char* vehicle_vendor;
  const char* other_vendor;
  unsigned domain;
};

class RogueReferences : public ::testing::TestWithParam<RogueCase> {};

TEST_P(RogueReferences, NoneAppliedAllCounted) {
  const RogueCase& c = GetParam();
  const TestDir test_dir(std::string("fault-rogue-") + c.name);
  const std::string& dir = test_dir.path();
  const ServiceRun vehicle_run = fault_run(c.vehicle_vendor, c.domain, 8, dir, "vehicle");
  const ServiceRun station_run = fault_run(c.other_vendor, c.domain, 7, dir, "station");
  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  ASSERT_EQ(testing::wait_ready(vehicle_run.ready, "the vehicle", testing::kDiscoveryBound, vehicle.get()), "");
  ASSERT_EQ(testing::wait_ready(station_run.ready, "the station", testing::kDiscoveryBound, station.get()), "");
  const std::string rogue_summary = dir + "/rogue_summary.yaml";
  // 150 rounds of the seven kinds at 700 samples/s: ~1.5 s of attack while the vehicle moves
  // (the rogue starts once the station tracks and the vehicle's reader has matched it).
  testing::ChildProcess rogue(fake_peer_binary(),
                              {"--vendor", c.other_vendor, "--domain", std::to_string(vehicle_run.domain), "--mode",
                               "rogue-station", "--rounds", "150", "--rate-hz", "700", "--peer-ready",
                               vehicle_run.ready, "--summary", rogue_summary},
                              dir + "/rogue.out");
  ASSERT_EQ(rogue.wait(20s), 0) << rogue.output();
  ASSERT_EQ(station->wait(20s), 0) << station->output();
  ASSERT_EQ(vehicle->wait(10s), 0) << vehicle->output();

  const auto sent = read_peer_summary(rogue_summary).counts;
  const auto vs = service::read_vehicle_summary(vehicle_run.summary);
  const runtime::InboxCounts& got = vs.reference;
  using safety::Verdict;
  std::printf("[figures] rogue sent valid=%lld non_finite=%lld out_of_range=%lld wrong_vehicle=%lld "
              "bad_quaternion=%lld stale=%lld duplicate=%lld; vehicle counted %s\n",
              static_cast<long long>(sent.at("valid")), static_cast<long long>(sent.at("non_finite")),
              static_cast<long long>(sent.at("out_of_range")), static_cast<long long>(sent.at("wrong_vehicle")),
              static_cast<long long>(sent.at("bad_quaternion")), static_cast<long long>(sent.at("stale")),
              static_cast<long long>(sent.at("duplicate")), got.summary().c_str());
  // Every kind counted under its own verdict. Best effort with KEEP_LAST 1 (one instance for
  // both writers) may overwrite a sample before the listener takes it: >= 95 %, never more
  // than was sent (the legit station sends none of these).
  const std::pair<Verdict, double> expected[] = {
      {Verdict::kForeignWriter, sent.at("valid")},
      {Verdict::kNonFinite, sent.at("non_finite")},
      {Verdict::kOutOfRange, sent.at("out_of_range")},
      {Verdict::kWrongVehicle, sent.at("wrong_vehicle")},
      {Verdict::kBadQuaternion, sent.at("bad_quaternion")},
      // Sequences are tracked per writer: the rogue's own old and repeated numbers are stale.
      {Verdict::kStaleSequence, sent.at("stale") + sent.at("duplicate")}};
  for (const auto& [verdict, n] : expected) {
    EXPECT_GE(got.rejected(verdict), 0.95 * n) << safety::to_string(verdict);
    EXPECT_LE(got.rejected(verdict), n) << safety::to_string(verdict);
  }
  EXPECT_EQ(got.rejected(Verdict::kBadMode), 0u);
  EXPECT_EQ(got.queue_overflow, 0u);
  EXPECT_EQ(got.writer_sessions, 1u) << "the session changed writer";

  // None applied: every accepted reference is one the legit station sent.
  Recording slog(station_run.log);
  const auto& ref_sent = slog.channel<msgs::Reference>("teleop/v1/reference/sent");
  slog.read();
  Recording vlog(vehicle_run.log);
  const auto& received = vlog.channel<msgs::Reference>("teleop/v1/reference/received");
  const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& ref_pose = vlog.channel<Pose>("vehicle/reference_pose_W");
  vlog.read();
  std::map<std::uint64_t, const msgs::Reference*> by_sequence;
  for (const auto& s : ref_sent) by_sequence[s.value.header.sequence_number] = &s.value;
  std::size_t legit = 0, foreign = 0;
  for (const auto& r : received) {
    const msgs::Reference& v = r.value;
    const auto it = by_sequence.find(v.header.sequence_number);
    if (it != by_sequence.end() && *it->second == v)
      ++legit;
    else
      ++foreign;
  }
  std::printf("[figures] vehicle accepted %zu legit references, %zu foreign\n", legit, foreign);
  EXPECT_EQ(foreign, 0u) << "a rogue reference reached the controller";
  EXPECT_GT(legit, 4000u);
  // Every accepted reference is in the log, unless the recorder said it dropped samples (its
  // ring fills when this machine starves the writer thread).
  const double logged = static_cast<double>(received.size() + got.queue_overflow);
  const double dropped = recorder_dropped(vehicle->output());
  ASSERT_GE(dropped, 0) << vehicle->output();
  EXPECT_LE(logged, got.accepted());
  EXPECT_GE(logged + dropped, got.accepted()) << "the log lacks accepted references";

  // The tracked reference never stepped: legit references move < 1 mm per cycle at 1 m/s.
  const auto rogue_start = static_cast<std::int64_t>(sent.at("start_ns"));
  const auto rogue_end = static_cast<std::int64_t>(sent.at("end_ns"));
  double max_step_m = 0;
  std::size_t track_in_attack = 0, hold_in_attack = 0;
  for (std::size_t i = 1; i < ref_pose.size(); ++i) {
    if (mode[i].log_ns < rogue_start || mode[i].log_ns > rogue_end + 100 * kMs) continue;
    (mode[i].value.mode == kTrack ? track_in_attack : hold_in_attack)++;
    if (mode[i].value.mode == kTrack && mode[i - 1].value.mode == kTrack &&
        mode[i].value.anchor_id == mode[i - 1].value.anchor_id)
      max_step_m = std::max(max_step_m, (position(ref_pose[i].value) - position(ref_pose[i - 1].value)).norm());
  }
  const auto report = integration::track_report(mode, received, rogue_start, rogue_end + 100 * kMs);
  std::printf("[figures] during the attack: %zu track / %zu hold cycles, largest reference step %.3f mm\n",
              track_in_attack, hold_in_attack, max_step_m * 1e3);
  EXPECT_GT(track_in_attack, 1000u) << "the vehicle was not tracking during the attack";
  EXPECT_EQ(report.unexplained_holds, 0);
  EXPECT_EQ(report.commanded_holds, 0) << "a rogue hold was applied";
  EXPECT_LT(max_step_m, 0.005) << "the tracked reference stepped";
}

INSTANTIATE_TEST_SUITE_P(Rogue, RogueReferences,
                         ::testing::Values(RogueCase{"vehicle_cyclonedds", "cyclonedds", "fastdds", 26},
                                           RogueCase{"vehicle_fastdds", "fastdds", "cyclonedds", 33}),
                         [](const ::testing::TestParamInfo<RogueCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace teleop::fault
