// A rogue Fast DDS participant (dds_rogue_writer, common/transport/test/fastdds) sends
// malformed payloads -- a bad CDR encapsulation, then truncated samples -- on the running
// vehicle's reference topic (best effort, type teleop_msgs::Reference), each followed by a
// few well-formed samples for another vehicle id. On either vendor the vehicle must survive,
// keep tracking the legit station throughout, and its summary and log must show the attack:
// the well-formed followers are counted as wrong_vehicle (so the reader still works after
// the garbage) and, where the vendor reports it, the malformed ones as vendor rejections.
//
// The rogue offers a 5 ms deadline (--deadline-ms 5): a reader asking for any deadline of at
// least that (or none, as the deployed config) matches it, else the vendors would refuse the
// match as incompatible QoS and the payloads would never arrive.
#include <cstdio>
#include <fstream>

#include "fault_support.hpp"
#include "summary.hpp"

namespace teleop::fault {
namespace {

using namespace std::chrono_literals;

struct MalformedCase {
  const char* name;
  const char* vehicle_vendor;
  std::uint32_t domain;
};

class MalformedPayload : public ::testing::TestWithParam<MalformedCase> {};

constexpr int kMalformed = 100;  // per mode
constexpr int kFollowers = 10;   // well-formed samples for vehicle 77 after each mode

TEST_P(MalformedPayload, VehicleSurvivesKeepsTrackingAndCounts) {
  const MalformedCase& c = GetParam();
  const TestDir test_dir(std::string("fault-malformed-") + c.name);
  const std::string& dir = test_dir.path();
  const ServiceRun vehicle_run = fault_run(c.vehicle_vendor, c.domain, 10, dir, "vehicle");
  const ServiceRun station_run = fault_run(c.vehicle_vendor, c.domain, 9, dir, "station", false);
  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  auto station = integration::start(Service::kStation, station_run);
  // The attack starts on a running session: both sides of every stream matched.
  ASSERT_EQ(testing::wait_ready(vehicle_run.ready, "the vehicle", testing::kDiscoveryBound, vehicle.get()), "");
  ASSERT_EQ(testing::wait_ready(station_run.ready, "the station", testing::kDiscoveryBound, station.get()), "");

  std::int64_t t_attack[2] = {0, 0};
  const char* modes[] = {"bad-encapsulation", "truncated"};
  for (int k = 0; k < 2; ++k) {
    t_attack[k] = monotonic_ns();
    // Both sides of the rogue's stream: the rogue waits for its writer's match, then for the
    // go file, which we write once the vehicle's reader has matched it too (the station's
    // writer and the rogue's: 2). Its match bound is ours.
    const std::string go_file = dir + "/go-" + modes[k];
    testing::ChildProcess rogue(rogue_writer_binary(),
                                {"--domain", std::to_string(c.domain), "--topic", "teleop/v1/reference", "--mode",
                                 modes[k], "--count", std::to_string(kMalformed), "--valid-after",
                                 std::to_string(kFollowers), "--best-effort", "--deadline-ms", "5",
                                 "--type-name", "teleop_msgs::Reference", "--go-file", go_file,
                                 "--match-timeout-ms", std::to_string(testing::kDiscoveryBound.count())},
                                dir + "/rogue-" + modes[k] + ".out");
    ASSERT_EQ(testing::wait_stream(vehicle_run.ready, "the vehicle", "reference", 2, testing::kDiscoveryBound,
                                   vehicle.get()),
              "")
        << "rogue: " << rogue.output();
    std::ofstream(go_file).flush();
    ASSERT_EQ(rogue.wait(30s), 0) << rogue.output();
    ASSERT_TRUE(vehicle->running()) << "the vehicle died of " << modes[k] << " payloads\n" << vehicle->output();
    // The rogue has left: the vehicle's reader is back to the station's writer alone, so the
    // next rogue's match is its own and not this one's lingering.
    const std::int64_t t_exit = monotonic_ns();
    ASSERT_EQ(testing::wait_stream_at_most(vehicle_run.ready, "the vehicle", "reference", 1, testing::kDiscoveryBound,
                                           vehicle.get()),
              "");
    std::printf("[figures] malformed (%s): %s rogue gone from the vehicle's view %.0f ms after it exited\n", c.name,
                modes[k], (monotonic_ns() - t_exit) * 1e-6);
  }
  const std::int64_t t_attack_end = monotonic_ns();
  ASSERT_EQ(station->wait(20s), 0) << station->output();
  ASSERT_EQ(vehicle->wait(10s), 0) << vehicle->output();

  const std::string out = vehicle->output();
  const runtime::InboxCounts counts = service::read_vehicle_summary(vehicle_run.summary).reference;
  const std::uint64_t wrong_vehicle = counts.rejected(safety::Verdict::kWrongVehicle);
  std::printf("[figures] malformed (%s): vehicle summary: reference %s\n", c.name, counts.summary().c_str());
  // The followers got through: the reader works after the garbage. Best effort on loopback.
  EXPECT_GE(wrong_vehicle, 2u * kFollowers - 2) << out;
  EXPECT_LE(wrong_vehicle, 2u * kFollowers) << out;
  // No malformed payload decoded into something that passed, or into a counted verdict other
  // than what the followers explain.
  EXPECT_EQ(counts.rejected_invalid(), wrong_vehicle) << out;
  // Fast DDS reports the failed deserializations (kSampleRejected); the summary must too.
  if (std::string(c.vehicle_vendor) == "fastdds") {
    EXPECT_GE(counts.vendor_rejected, 1u) << out;
  }

  Recording vlog(vehicle_run.log);
  const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& received = vlog.channel<msgs::Reference>("teleop/v1/reference/received");
  const auto& state = vlog.channel<msgs::VehicleState>("teleop/v1/vehicle_state/sent");
  vlog.read();
  ASSERT_FALSE(state.empty());
  std::printf("[figures] malformed (%s): vehicle log: last VehicleState references_rejected=%llu\n", c.name,
              static_cast<unsigned long long>(state.back().value.references_rejected));
  // The vehicle's own count (every verdict but accepted, late ones too: vehicle_node.cpp).
  EXPECT_EQ(state.back().value.references_rejected, counts.rejected());
  for (const auto& r : received) ASSERT_EQ(r.value.header.vehicle_id, 1u);

  const auto report = integration::track_report(mode, received, t_attack[0], t_attack_end);
  std::printf("[figures] malformed (%s): during the attack (%.1f s) %zu track / %zu hold cycles, largest "
              "reference gap %.1f ms\n",
              c.name, (t_attack_end - t_attack[0]) * 1e-9, report.track, report.hold, report.max_reference_gap_ms);
  EXPECT_GT(report.track_fraction(), 0.95) << "the vehicle stopped tracking during the attack";
  // Late samples are a receiver stall's backlog: only after a reference gap over 100 ms.
  if (report.max_reference_gap_ms <= 100.0) {
    EXPECT_EQ(counts.rejected(safety::Verdict::kLate), 0u) << out;
  }
  EXPECT_EQ(report.unexplained_holds, 0);
}

INSTANTIATE_TEST_SUITE_P(Malformed, MalformedPayload,
                         ::testing::Values(MalformedCase{"vehicle_fastdds", "fastdds", 27},
                                           MalformedCase{"vehicle_cyclonedds", "cyclonedds", 28}),
                         [](const ::testing::TestParamInfo<MalformedCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace teleop::fault
