// The station's exit summary at a 2 s round trip (1 s per direction through the impairment
// layer, +-3 ms of uniform jitter each way): teleop-station and teleop-vehicle as two
// processes over Fast DDS on loopback, the station recording. The summary's rtt_us
// percentiles must match the exact nearest-rank percentiles of the round trips the station
// logged (station/round_trip, read back with the project's MCAP reader): both come from the
// same fresh echoes, so they differ only by the summary histogram's resolution,
// stats::LogHistogram::kRelativeError (0.195 %), well inside the 1 % the project promises.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

#include "log/reader.hpp"
#include "log/signals.hpp"
#include "process.hpp"
#include "stats/histogram.hpp"
#include "summary.hpp"

namespace teleop::service {
namespace {

using testing::ChildProcess;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(RttSummary, PercentilesAtTwoSecondsRoundTripMatchTheLog) {
  const std::string dir = testing::make_temp_dir("rtt_summary");
  const std::string dds = "dds: {domain_id: 172}\n";
  write(dir + "/station.yaml", dds +
        "link: {impair: {reference: {enabled: true, delay_s: 1.0, jitter: {kind: uniform, a: 0.003}, seed: 11}}}\n");
  write(dir + "/vehicle.yaml", dds +
        "link: {impair: {feedback: {enabled: true, delay_s: 1.0, jitter: {kind: uniform, a: 0.003}, seed: 12},"
        " vehicle_state: {enabled: true, delay_s: 1.0, seed: 13}}}\n");
  // Vehicle first, for longer than the station; the station runs 8 s: ~2 s until the first
  // echo, then ~6 s of echoes (those the jitter does not reorder: thousands, so p99.9 is over several).
  ChildProcess vehicle(testing::binary_path("services/vehicle/teleop-vehicle"),
                       {"--config", testing::source_path("deploy/config/vehicle.yaml"), "--config",
                        dir + "/vehicle.yaml", "--world", testing::source_path("deploy/worlds/whiteboard.yaml"),
                        "--duration", "20"},
                       dir + "/vehicle.out");
  ChildProcess station(testing::binary_path("services/station/teleop-station"),
                       {"--config", testing::source_path("deploy/config/station.yaml"), "--config",
                        dir + "/station.yaml", "--scenario", testing::source_path("deploy/scenarios/push_and_slide.yaml"),
                        "--duration", "8", "--log", dir + "/station.mcap", "--summary",
                        dir + "/station_summary.yaml"},
                       dir + "/station.out");
  // 8 s of run + discovery + the recorder's close; 60 s leaves room for a loaded machine.
  ASSERT_EQ(station.wait(std::chrono::seconds(60)), 0) << station.output();
  vehicle.stop();

  const StationSummary s = read_station_summary(dir + "/station_summary.yaml");
  std::vector<double> logged_us;
  log::Reader reader(dir + "/station.mcap");
  reader.for_each<log::signals::RoundTrip>("station/round_trip", [&](const log::signals::RoundTrip& r,
                                                                      const log::MessageView&) {
    logged_us.push_back(r.rtt_s * 1e6);
  });
  ASSERT_GE(logged_us.size(), 1000u) << station.output();
  // The recorder may drop under load (it says so in its counters); the summary sees every echo.
  EXPECT_EQ(s.rtt_us.n, logged_us.size());
  std::sort(logged_us.begin(), logged_us.end());
  std::printf("rtt_us n: summary %llu logged %zu\n", static_cast<unsigned long long>(s.rtt_us.n), logged_us.size());
  const struct {
    const char* name;
    double summary, logged;
  } rows[] = {{"p50", s.rtt_us.p50, stats::nearest_rank(logged_us, 0.5)},
              {"p99", s.rtt_us.p99, stats::nearest_rank(logged_us, 0.99)},
              {"p99.9", s.rtt_us.p999, stats::nearest_rank(logged_us, 0.999)},
              {"max", s.rtt_us.max, logged_us.back()}};
  for (const auto& r : rows) {
    std::printf("rtt_us %-5s summary %.1f logged %.1f (%+.4f %%)\n", r.name, r.summary, r.logged,
                100.0 * (r.summary - r.logged) / r.logged);
    EXPECT_NEAR(r.summary, r.logged, stats::LogHistogram::kRelativeError * r.logged) << r.name;
    EXPECT_NEAR(r.summary, r.logged, 0.01 * r.logged) << r.name << ": the 1 % promise";
  }
  // Really a 2 s round trip with a spread (the old overflow bin answered every percentile with max).
  EXPECT_NEAR(s.rtt_us.p50, 2.0e6, 0.05e6);
  EXPECT_LT(s.rtt_us.p50, s.rtt_us.max);
}

}  // namespace
}  // namespace teleop::service
