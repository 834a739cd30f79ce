// A sender whose stamps jump by +1 h and then -1 h (fault_fake_peer --mode station-clock-jump: 1 s
// of true stamps, 1 s at +1 h, 1 s at -1 h, then silence). The vehicle's watchdog runs on its
// own steady clock (receive times), so:
//  * no false trip: it tracks through both jumps without a single hold or timeout;
//  * no missed timeout: when the sender goes silent it holds within reference_timeout + one
//    period of the last reference, although the last stamps claim to be an hour old (or an
//    hour in the future).
#include <cstdio>
#include <limits>
#include <thread>

#include "fault_support.hpp"
#include "summary.hpp"

namespace teleop::fault {
namespace {

using namespace std::chrono_literals;

struct JumpCase {
  const char* name;
  const char* receiver_vendor;  // the service under test
  const char* sender_vendor;
  std::uint32_t domain;
};

class ClockJump : public ::testing::TestWithParam<JumpCase> {};

constexpr const char* kPhases = "0:1.0,3600:1.0,-3600:1.0";  // true stamps, +1 h, -1 h [s:s]

// Runs fault_fake_peer in `mode` (1 s per phase, then silence for 0.8 s) and reads its
// --summary. Phases are told apart by sequence number: the impostor numbers every publish of
// the jumping stream.
struct Sender {
  std::string output;
  PeerSummary summary;
  std::int64_t t_first = 0;         // start of phase 0 [ns, CLOCK_MONOTONIC]
  std::int64_t t_last_publish = 0;  // last publish before the silence
  std::uint64_t end0 = 0, end1 = 0;  // last sequence number of phases 0 and 1
  bool ok = false;
};
// Its phases start once every stream has matched on both sides (the service's side from
// `service_ready`, its --ready file).
Sender run_sender(const JumpCase& c, unsigned domain, const char* mode, const std::string& dir,
                  const std::string& service_ready) {
  Sender s;
  const std::string summary = dir + "/sender_summary.yaml";
  testing::ChildProcess sender(fake_peer_binary(),
                               {"--vendor", c.sender_vendor, "--domain", std::to_string(domain), "--mode", mode,
                                "--phases", kPhases, "--linger-s", "0.8", "--peer-ready", service_ready,
                                "--summary", summary},
                               dir + "/sender.out");
  // Discovery (fault_fake_peer --wait-s 20, testing::kDiscoveryBound) + 3 s of phases + 0.8 s.
  const int rc = sender.wait(30s);
  s.output = sender.output();
  if (rc != 0) return s;
  s.summary = read_peer_summary(summary);
  const auto& p = s.summary.phases;
  if (p.size() != 3) return s;
  s.t_first = p[0].start_ns;
  s.t_last_publish = p[2].last_publish_ns;
  s.end0 = p[0].published;
  s.end1 = s.end0 + p[1].published;
  s.ok = true;
  return s;
}

// What the receiver's log says of the jumping stream: mean stamp - receive time per phase,
// samples per phase, and the largest gap between receive times (and its phase).
struct Skews {
  double skew_s[3] = {0, 0, 0};
  std::size_t n[3] = {0, 0, 0};
  std::int64_t max_gap_ns = 0;
  int gap_phase = -1;
};
template <class T>
Skews skews(const std::vector<Stamped<T>>& received, const Sender& s) {
  Skews k;
  for (std::size_t i = 0; i < received.size(); ++i) {
    const std::uint64_t seq = received[i].value.header.sequence_number;
    const int p = seq <= s.end0 ? 0 : seq <= s.end1 ? 1 : 2;
    k.skew_s[p] += (received[i].value.header.stamp_ns - received[i].log_ns) * 1e-9;
    ++k.n[p];
    if (i > 0 && received[i].log_ns - received[i - 1].log_ns > k.max_gap_ns) {
      k.max_gap_ns = received[i].log_ns - received[i - 1].log_ns;
      k.gap_phase = p;
    }
  }
  for (int p = 0; p < 3; ++p) k.skew_s[p] = k.n[p] ? k.skew_s[p] / k.n[p] : 0;
  return k;
}

// The jumps were real, and most samples of each phase arrived.
void expect_jumps(const Skews& k, const char* what, const char* name) {
  std::printf("[figures] %s (%s): stamp - receive time per phase %.3f s, %+.1f s, %+.1f s (%zu, %zu, %zu samples), "
              "largest receive gap %.1f ms in phase %d\n",
              what, name, k.skew_s[0], k.skew_s[1], k.skew_s[2], k.n[0], k.n[1], k.n[2], k.max_gap_ns * 1e-6,
              k.gap_phase);
  EXPECT_NEAR(k.skew_s[0], 0.0, 0.05);
  EXPECT_NEAR(k.skew_s[1], 3600.0, 0.05);
  EXPECT_NEAR(k.skew_s[2], -3600.0, 0.05);
  for (int p = 0; p < 3; ++p) EXPECT_GT(k.n[p], 800u) << "phase " << p << " mostly lost";
}

TEST_P(ClockJump, WatchdogUsesItsOwnClock) {
  const JumpCase& c = GetParam();
  const TestDir test_dir(std::string("fault-jump-") + c.name);
  const std::string& dir = test_dir.path();
  const ServiceRun vehicle_run = fault_run(c.receiver_vendor, c.domain, 30, dir, "vehicle");
  auto vehicle = integration::start(Service::kVehicle, vehicle_run);
  const Sender sender = run_sender(c, c.domain, "station-clock-jump", dir, vehicle_run.ready);
  ASSERT_TRUE(sender.ok) << sender.output;
  ASSERT_EQ(vehicle->stop(), 0) << vehicle->output();
  const std::int64_t t_first = sender.t_first, t_last_publish = sender.t_last_publish;

  Recording vlog(vehicle_run.log);
  const auto& mode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& received = vlog.channel<msgs::Reference>("teleop/v1/reference/received");
  vlog.read();
  std::printf("[figures] clock jump (%s): sender re-armed %lld times\n", c.name,
              static_cast<long long>(sender.summary.counts.at("rearms")));
  expect_jumps(skews(received, sender), "clock jump", c.name);

  // No false trip: track from shortly after the first reference to the last, no hold between.
  const std::int64_t t_track = integration::first_track_ns(mode);
  ASSERT_GE(t_track, 0) << "the vehicle never tracked the fake station\n" << vehicle->output();
  EXPECT_LT(t_track, t_first + 200 * kMs);
  const auto report = integration::track_report(mode, received, t_track, t_last_publish);
  std::printf("[figures] clock jump (%s): %zu track / %zu hold cycles while the stamps jumped, largest reference "
              "gap %.1f ms\n",
              c.name, report.track, report.hold, report.max_reference_gap_ms);
  // A hold is legitimate only after a real silence on the vehicle's clock (a loaded 2-core
  // machine can deschedule a process for > 100 ms); a jump alone must never cause one.
  EXPECT_EQ(report.unexplained_holds, 0);
  if (report.max_reference_gap_ms <= 100.0) {
    EXPECT_EQ(report.hold, 0u) << "the watchdog tripped on a stamp jump (watchdog holds " << report.watchdog_holds
                               << ")";
  } else {
    std::printf("[figures] a real %.1f ms stall happened: %d watchdog hold(s) are the right answer to it\n",
                report.max_reference_gap_ms, report.watchdog_holds);
  }

  // No missed timeout: the hold after the silence.
  const std::size_t hold_at = find_switch(mode, kTrack, kHold, t_last_publish - 5 * kMs);
  ASSERT_GT(hold_at, 0u) << "the vehicle kept tracking a silent sender whose stamps said otherwise";
  const HoldFigures h = hold_figures(mode, received, hold_at);
  std::printf("[figures] clock jump (%s): sender silent, stamps -1 h: hold %.3f ms after the last reference (last "
              "track tick %.3f ms, tick gap %.3f ms)\n",
              c.name, h.hold_latency_ns * 1e-6, h.last_track_age_ns * 1e-6, h.tick_gap_ns * 1e-6);
  EXPECT_LE(h.last_track_age_ns, kReferenceTimeoutNs);
  EXPECT_LE(h.hold_latency_ns, integration::watchdog_bound_ns(kReferenceTimeoutNs, kPeriodNs, h.tick_gap_ns));
  EXPECT_GE(h.hold_latency_ns, kReferenceTimeoutNs) << "held before the timeout";

  const auto summary = service::read_vehicle_summary(vehicle_run.summary);
  EXPECT_EQ(summary.reference.rejected_invalid(), 0u) << vehicle->output();
  // Late samples are a receiver stall's backlog: only after a gap over the watchdog timeout.
  if (report.max_reference_gap_ms <= 100.0) {
    EXPECT_EQ(summary.reference.rejected(safety::Verdict::kLate), 0u);
  }
  EXPECT_EQ(summary.reference_timeouts, static_cast<std::uint64_t>(1 + report.watchdog_holds)) << vehicle->output();
}

// The same on the station's side (fault_fake_peer --mode vehicle-clock-jump: a vehicle
// impostor in contact whose Feedback and VehicleState stamps jump by +1 h and -1 h, then
// silence). The station's feedback watchdog runs on receive times, so:
//  * no false trip: the interaction wrench never fades to zero while feedback flows;
//  * no missed timeout: after the silence it ramps to zero within feedback.timeout_s + one
//    period of the last Feedback.
TEST_P(ClockJump, StationFeedbackWatchdogUsesItsOwnClock) {
  const JumpCase& c = GetParam();
  const TestDir test_dir(std::string("fault-jump-station-") + c.name);
  const std::string& dir = test_dir.path();
  const ServiceRun station_run = fault_run(c.receiver_vendor, c.domain + 10, 30, dir, "station");
  auto station = integration::start(Service::kStation, station_run);
  const Sender sender = run_sender(c, station_run.domain, "vehicle-clock-jump", dir, station_run.ready);
  ASSERT_TRUE(sender.ok) << sender.output;
  ASSERT_EQ(station->stop(), 0) << station->output();
  const std::int64_t t_first = sender.t_first, t_last_publish = sender.t_last_publish;

  Recording slog(station_run.log);
  const auto& feedback = slog.channel<msgs::Feedback>("teleop/v1/feedback/received");
  const auto& interaction = slog.channel<Wrench>("station/feedback_interaction_M");
  slog.read();
  ASSERT_FALSE(feedback.empty()) << station->output();
  const Skews k = skews(feedback, sender);
  expect_jumps(k, "station clock jump", c.name);
  const std::int64_t max_gap_ns = k.max_gap_ns;

  // No false trip: from 50 ms after the first received Feedback to the last one, the
  // interaction wrench is never zero (a stamp an hour old or ahead would zero or freeze it).
  const std::int64_t t_from = feedback.front().log_ns + 50 * kMs;
  const std::int64_t t_last_fb = feedback.back().log_ns;
  EXPECT_LT(feedback.front().log_ns, t_first + 500 * kMs);
  std::size_t ticks = 0, zero_ticks = 0;
  double min_N = std::numeric_limits<double>::infinity();
  for (const auto& w : interaction) {
    if (w.log_ns < t_from || w.log_ns > t_last_fb) continue;
    ++ticks;
    const double f = norm6(w.value.wrench);
    min_N = std::min(min_N, f);
    zero_ticks += f == 0.0;
  }
  std::printf("[figures] station clock jump (%s): %zu ticks while the stamps jumped, %zu with zero interaction "
              "feedback, smallest %.3f N\n",
              c.name, ticks, zero_ticks, min_N);
  // Enough ticks to show it: the window is about 3 s; a loaded loop skips its missed cycles,
  // so at least half of the window's cycles.
  EXPECT_GT(t_last_fb - t_from, 2500 * kMs);
  EXPECT_GE(ticks, static_cast<std::size_t>((t_last_fb - t_from) / kPeriodNs / 2));
  if (max_gap_ns < kFeedbackTimeoutNs) {
    EXPECT_EQ(zero_ticks, 0u) << "the feedback watchdog tripped on a stamp jump";
  } else {
    std::printf("[figures] a real %.1f ms stall happened: a fade to zero is the right answer to it\n",
                max_gap_ns * 1e-6);
  }

  // No missed timeout: the fade after the silence, although the last stamps claim -1 h.
  EXPECT_LE(t_last_fb, t_last_publish + 20 * kMs);
  const FadeFigures f = fade_figures(interaction, t_last_fb, std::numeric_limits<std::int64_t>::max());
  std::printf("[figures] station clock jump (%s): sender silent, stamps -1 h: interaction %.2f N -> 0 at %.3f ms "
              "after the last Feedback (ramp: %s)\n",
              c.name, f.before_N, f.zero_after_ns * 1e-6, f.gradual ? "yes" : "no");
  EXPECT_GT(f.before_N, 1.0);
  ASSERT_GE(f.zero_after_ns, 0) << "the station kept rendering a silent vehicle's feedback";
  EXPECT_GE(f.zero_after_ns, kFeedbackTimeoutNs - kPeriodNs) << "zero before the timeout";
  EXPECT_LE(f.zero_after_ns, integration::watchdog_bound_ns(kFeedbackTimeoutNs, kPeriodNs, f.tick_gap_ns));
  expect_ramp(f, c.name);
  EXPECT_EQ(f.after_max_N, 0.0);

  const auto summary = service::read_station_summary(station_run.summary);
  EXPECT_EQ(summary.feedback.rejected_invalid(), 0u) << station->output();
  if (max_gap_ns < kFeedbackTimeoutNs) {
    EXPECT_EQ(summary.feedback.rejected(safety::Verdict::kLate), 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(ClockJump, ClockJump,
                         ::testing::Values(JumpCase{"receiver_fastdds", "fastdds", "cyclonedds", 24},
                                           JumpCase{"receiver_cyclonedds", "cyclonedds", "fastdds", 25}),
                         [](const ::testing::TestParamInfo<JumpCase>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace teleop::fault
