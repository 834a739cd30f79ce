// teleop-linkcheck as two processes over Fast DDS on loopback, each side impairing its own
// outgoing stream through the link layer (0.5 s + 10 % Bernoulli loss per direction: a 1 s
// round trip). The pinger's `lost` must be the pings that were really never answered: the
// pings minus the pongs the pong side's link delivered (its impairment counters), not the
// pings still in flight when the last one left. Results are read from both sides' --summary.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "config/yaml_map.hpp"
#include "process.hpp"

namespace teleop {
namespace {

using testing::ChildProcess;

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
std::string linkcheck() { return testing::binary_path("services/linkcheck/teleop-linkcheck"); }

TEST(Linkcheck, LostCountsOnlyUnansweredPingsAtOneSecondRoundTrip) {
  const std::string dir = testing::make_temp_dir("linkcheck_lost");
  write(dir + "/ping.yaml",
        "dds: {domain_id: 171}\nlink: {impair: {ping: {enabled: true, delay_s: 0.5, loss: {kind: bernoulli, p: 0.1}, seed: 3}}}\n");
  write(dir + "/pong.yaml",
        "dds: {domain_id: 171}\nlink: {impair: {pong: {enabled: true, delay_s: 0.5, loss: {kind: bernoulli, p: 0.1}, seed: 4}}}\n");
  // The role and topic id come from the deployed service configs (station pings, vehicle answers).
  ChildProcess pong(linkcheck(),
                    {"--config", testing::source_path("deploy/config/vehicle.yaml"), "--config", dir + "/pong.yaml",
                     "--summary", dir + "/pong_summary.yaml"},
                    dir + "/pong.out");
  ChildProcess ping(linkcheck(),
                    {"--config", testing::source_path("deploy/config/station.yaml"), "--config", dir + "/ping.yaml",
                     "--rate", "200", "--warmup", "1", "--duration", "2", "--summary", dir + "/ping_summary.yaml"},
                    dir + "/ping.out");
  // Discovery + 3 s of pings + at most 1.5 x 1 s + 0.2 s of waiting: 60 s on a loaded machine.
  ASSERT_EQ(ping.wait(std::chrono::seconds(60)), 0) << ping.output();
  ASSERT_EQ(pong.stop(), 0) << pong.output();

  const config::Map p = config::Map::load_file(dir + "/ping_summary.yaml");
  const config::Map q = config::Map::load_file(dir + "/pong_summary.yaml");
  EXPECT_EQ(p.required<std::string>("role"), "ping");
  EXPECT_EQ(q.required<std::string>("role"), "pong");
  const auto sent = p.required<std::uint64_t>("sent");
  const auto lost = p.required<std::uint64_t>("lost");
  const auto pongs_delivered = q.child("link").required<std::uint64_t>("delivered");
  ASSERT_GT(sent, 400u);  // 3 s at 200 Hz, less the slots a loaded machine skips
  // Every pong the link delivered reached the pinger (loopback drops nothing at 200 Hz), and
  // none is counted lost for being late.
  EXPECT_EQ(lost, sent - pongs_delivered) << ping.output();
  EXPECT_EQ(p.required<std::uint64_t>("answered"), pongs_delivered);
  // ~1 s x 200 Hz were in flight when the last ping left: what the old 200 ms grace lost.
  EXPECT_GT(p.required<std::uint64_t>("in_flight_at_end"), 100u);
  // The wait is bounded by 1.5 x the largest round trip (~1 s) + 0.2 s; 0.3 s for scheduling.
  EXPECT_LT(p.required<double>("waited_s"), 1.5 * p.child("rtt_us").required<double>("max") * 1e-6 + 0.5);
  // The true loss, 1 - 0.9^2 = 19 %, within 4 standard errors of a binomial over `sent`.
  const double pct = p.required<double>("lost_percent");
  const double se = 100.0 * std::sqrt(0.19 * 0.81 / static_cast<double>(sent));
  EXPECT_NEAR(pct, 19.0, 4 * se);
  EXPECT_NEAR(p.child("rtt_us").required<double>("p50"), 1.0e6, 0.05e6);
}

TEST(Linkcheck, NoRoleWithoutAServiceConfigIsAnError) {
  const std::string dir = testing::make_temp_dir("linkcheck_role");
  write(dir + "/no_side.yaml", "link: {release_priority: 0}\n");  // neither station: nor vehicle:
  ChildProcess c(linkcheck(), {"--config", dir + "/no_side.yaml"}, dir + "/out.txt");
  EXPECT_EQ(c.wait(std::chrono::seconds(30)), 2);
  EXPECT_NE(c.output().find("no role: give --role ping|pong, or a station's or a vehicle's --config"), std::string::npos)
      << c.output();
}

}  // namespace
}  // namespace teleop
