// Acceptance 4 and 5 (peer loss): SIGKILL the vehicle while it pushes on the board.
//  * its log opens with the reader, the torn tail is reported, and it holds the run up to the
//    last flush (last vehicle/mode sample close to the kill, on the same monotonic clock);
//  * the station goes to its safe state: the rendered interaction feedback fades to zero
//    within feedback.timeout_s (100 ms) of the last Feedback received, and stays there.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "msgs/watchdog.hpp"

namespace teleop::integration {
namespace {

using namespace std::chrono_literals;
using log::signals::ModeSignal;
using log::signals::Wrench;

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kFeedbackTimeoutNs = msgs::kWatchdogTimeoutNs;   // station feedback.timeout_s
constexpr std::int64_t kPeriodNs = 1 * kMs;
// See station_kill_test.cpp: 50 ms flush interval; 100 ms bound + 50 ms writer lateness.
constexpr std::int64_t kLogLossBoundNs = 150 * kMs;

double norm6(const Wrench& w) {
  double s = 0;
  for (double x : w.wrench) s += x * x;
  return std::sqrt(s);
}

TEST(VehicleKill, LogSurvivesAndStationFadesInteractionFeedback) {
  const TestDir dir("integ-kill-vehicle");
  const std::string scenario = scenario_path("push_short.yaml");
  const ServiceRun vehicle_run = service_run("fastdds", 66, scenario, 40, dir, "vehicle");
  const ServiceRun station_run = service_run("cyclonedds", 66, scenario, 40, dir, "station");

  auto vehicle = start(Service::kVehicle, vehicle_run);
  auto station = start(Service::kStation, station_run);
  // The kill is a point in the operator's script (push_short.yaml, whose clock starts at the
  // first arming): contact at ~5.5 s, the 6 N push from 6 s with its 0.5 s ramp, then the
  // impact rings out; at 8.5 s of the script the tool presses on the board steadily. So: the
  // first Feedback in contact received at >= 8.5 s of the script. (Waiting for the first
  // contact force instead once killed at the impact transient, 0.75 N at the kill.)
  const ScenarioPoint pushing = wait_scenario_feedback(station_run.log, station_run.vehicle_id, 8.5,
                                                       [](const msgs::Feedback& f) { return f.in_contact; });
  ASSERT_EQ(pushing.failure, "") << station->output() << vehicle->output();
  ASSERT_TRUE(vehicle->running()) << vehicle->output();
  const std::int64_t t_kill = monotonic_ns();
  vehicle->signal(SIGKILL);
  EXPECT_EQ(vehicle->wait(2000ms), 128 + SIGKILL);
  // The station fades its interaction feedback to zero: the feedback timeout (100 ms) and
  // the ramp, plus the log's flush; 2 s for a loaded machine.
  EXPECT_GE(wait_logged<Wrench>(station_run.log, "station/feedback_interaction_M",
                                [](const Wrench& w) { return norm6(w) == 0.0; }, std::chrono::milliseconds(2000),
                                t_kill),
            0)
      << station->output();
  EXPECT_EQ(station->stop(), 0) << station->output();

  // The vehicle's log.
  Recording vlog(vehicle_run.log);
  const auto& vmode = vlog.channel<ModeSignal>("vehicle/mode");
  const auto& contact = vlog.channel<Wrench>("vehicle/wrench_ext_S");
  ASSERT_NO_THROW(vlog.read());
  EXPECT_FALSE(vlog.summary().complete);
  EXPECT_TRUE(vlog.summary().torn_tail);
  ASSERT_FALSE(vmode.empty());
  ASSERT_FALSE(contact.empty());
  const std::int64_t lost = t_kill - vmode.back().log_ns;
  std::printf("[figures] killed vehicle's log: torn tail at byte %llu of %llu, %zu mode samples, last one "
              "%.1f ms before the kill, mode then %s, |f| %.2f N\n",
              static_cast<unsigned long long>(vlog.summary().valid_end),
              static_cast<unsigned long long>(vlog.summary().file_size), vmode.size(), lost * 1e-6,
              vmode.back().value.mode == 1 ? "track" : "hold", norm6(contact.back().value));
  EXPECT_LT(lost, kLogLossBoundNs);
  EXPECT_GT(lost, -5 * kMs);
  EXPECT_EQ(vmode.back().value.mode, 1) << "the vehicle was not tracking when killed";

  // The station: feedback stops, the interaction feedback fades out.
  Recording slog(station_run.log);
  const auto& feedback = slog.channel<msgs::Feedback>("teleop/v1/feedback/received");
  const auto& interaction = slog.channel<Wrench>("station/feedback_interaction_M");
  slog.read();
  EXPECT_TRUE(slog.summary().complete) << "SIGTERM must leave a complete log";
  ASSERT_FALSE(feedback.empty());
  const std::int64_t t_last_fb = feedback.back().log_ns;
  EXPECT_LT(t_last_fb, t_kill + 20 * kMs);
  EXPECT_TRUE(feedback.back().value.in_contact) << "not in contact when the vehicle died";
  double before = 0;  // rendered interaction just before the last feedback
  std::int64_t t_zero = -1, t_before_zero = t_last_fb;  // the zero tick and the tick before it
  double after_max = 0;  // largest rendered interaction once zero was reached
  for (const auto& w : interaction) {
    if (w.log_ns <= t_last_fb) before = norm6(w.value);
    if (w.log_ns > t_last_fb && t_zero < 0 && norm6(w.value) == 0.0) t_zero = w.log_ns;
    if (t_zero < 0) t_before_zero = w.log_ns;
    if (t_zero >= 0 && w.log_ns >= t_zero) after_max = std::max(after_max, norm6(w.value));
  }
  ASSERT_GE(t_zero, 0) << "the interaction feedback never went to zero";
  std::printf("[figures] vehicle kill -9: interaction feedback %.2f N -> 0 at %.3f ms after the last "
              "Feedback (%.1f ms after the kill)\n",
              before, (t_zero - t_last_fb) * 1e-6, (t_zero - t_kill) * 1e-6);
  EXPECT_GT(before, 1.0) << "nothing was rendered before the loss: the test proves nothing";
  // Zero at age >= timeout, on the first station tick after it (the tick before still rendered).
  EXPECT_LE(t_before_zero - t_last_fb, kFeedbackTimeoutNs) << "a tick after the timeout still rendered feedback";
  EXPECT_LE(t_zero - t_last_fb, watchdog_bound_ns(kFeedbackTimeoutNs, kPeriodNs, t_zero - t_before_zero));
  EXPECT_EQ(after_max, 0.0) << "interaction feedback came back without a vehicle";
}

}  // namespace
}  // namespace teleop::integration
