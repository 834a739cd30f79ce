// teleop-station: the operator's machine. Reads the haptic handle, generates SE(3) rate-
// control references (eq. 8-9) for the vehicle over DDS, renders recentering + interaction
// feedback (eq. 10-12) from the vehicle's Feedback, and records the session.
//
//   teleop-station --config deploy/config/station.yaml [--vendor cyclonedds] ...
#include <cstdio>
#include <thread>

#include "devices/simulated_haptic_device.hpp"
#include "runtime/dds_bridge.hpp"
#include "link_summary.hpp"
#include "session_log.hpp"
#include "sim/scenario.hpp"
#include "station_config.hpp"

using namespace teleop;
using namespace std::chrono_literals;

namespace {

const char* kWhat =
    "The station service: operator + haptic device. Sends Reference at the loop rate, renders\n"
    "the vehicle's Feedback, arms once the vehicle's state is known, records to MCAP.";

station::OperatorCommand to_command(devices::DeviceButton b) {
  switch (b) {
    case devices::DeviceButton::kArm: return station::OperatorCommand::kArm;
    case devices::DeviceButton::kDisarm: return station::OperatorCommand::kDisarm;
    case devices::DeviceButton::kNone: break;
  }
  return station::OperatorCommand::kNone;
}

int run(const service::StationConfig& cfg) {
  const auto& run_cfg = cfg.common.run;
  const sim::Scenario& scenario = cfg.scenario;

  auto participant = transport::make_participant(cfg.common.dds);
  const std::uint32_t id = run_cfg.vehicle_id;
  runtime::Doorbell bell;
  runtime::Outbox<msgs::Reference> reference_out(*participant, transport::topic_name(id, "reference"),
                                                 cfg.reference_qos, bell, cfg.link.for_stream("reference"),
                                                 {cfg.link.release_priority});
  runtime::Inbox<msgs::Feedback, safety::FeedbackLimits> feedback_in(
      *participant, transport::topic_name(id, "feedback"), cfg.feedback_qos, id, cfg.feedback_limits,
      cfg.writer_handover_ns);
  runtime::Inbox<msgs::VehicleState, safety::StateLimits> state_in(
      *participant, transport::topic_name(id, "vehicle_state"), cfg.state_qos, id, cfg.state_limits,
      cfg.writer_handover_ns);
  runtime::PublisherThread publisher(bell);
  publisher.add(reference_out);

  devices::SimulatedHapticDevice device(cfg.haptic, scenario);
  station::StationCore core(cfg.core);

  service::SessionLog slog(run_cfg.log);
  const auto ch_ref = slog.channel<msgs::Reference>(transport::topic_name(id, "reference") + "/sent");
  const auto ch_fb = slog.channel<msgs::Feedback>(transport::topic_name(id, "feedback") + "/received");
  const auto ch_state =
      slog.channel<msgs::VehicleState>(transport::topic_name(id, "vehicle_state") + "/received");
  const auto ch_handle = slog.channel<log::signals::Pose>("station/handle_pose_M", {{"frame", "M"}});
  const auto ch_handle_twist = slog.channel<log::signals::Twist>("station/handle_twist_H", {{"frame", "H"}});
  const auto ch_human = slog.channel<log::signals::Wrench>("station/human_wrench_H", {{"frame", "H"}});
  const auto ch_human_act =
      slog.channel<log::signals::Wrench>("station/human_active_wrench_H", {{"frame", "H"}});
  const auto ch_fb_total = slog.channel<log::signals::Wrench>("station/feedback_total_M", {{"frame", "M"}});
  const auto ch_fb_ext = slog.channel<log::signals::Wrench>("station/feedback_interaction_M", {{"frame", "M"}});
  const auto ch_mode = slog.channel<log::signals::ModeSignal>("station/mode");
  const auto ch_passivity = slog.channel<log::signals::Twist>(
      "station/passivity", {{"fields", "power_W, observed_J, damping, dissipated_J, energy_in_J, energy_out_J"}});
  const auto ch_counters = slog.channel<log::signals::Counters>(
      "station/counters",
      {{"names", "feedback_accepted,feedback_rejected,state_accepted,state_rejected,feedback_deadline_missed,"
                 "intended_axis,armed,status"}});

  // Shared with the main thread after the loop stops (joined): plain members are fine.
  runtime::MicrosHistogram rtt_us;
  msgs::Feedback latest_fb;
  msgs::VehicleState latest_state;
  bool have_fb = false, have_state = false;
  double fb_received_t = 0.0;
  double max_contact_force = 0.0;
  std::uint64_t arms = 0;
  bool was_armed = false;
  std::atomic<bool> done{false};
  const double t_start = runtime::monotonic_ns() * 1e-9;
  const double scenario_len = sim::total_duration_s(scenario);

  runtime::RealtimeLoop loop(cfg.common.realtime);
  publisher.start();
  loop.start([&](const runtime::Tick& tick) {
    const double t = tick.now_ns * 1e-9;
    bool fresh_fb = false;
    feedback_in.drain([&](const runtime::Received<msgs::Feedback>& r) {
      latest_fb = r.sample;
      fb_received_t = r.received_ns * 1e-9;
      have_fb = fresh_fb = true;
      slog.record(ch_fb, r.sample, r.received_ns, r.sample.header.stamp_ns);
    });
    state_in.drain([&](const runtime::Received<msgs::VehicleState>& r) {
      latest_state = r.sample;
      have_state = true;
      slog.record(ch_state, r.sample, r.received_ns, r.sample.header.stamp_ns);
    });

    const devices::HandleReading h = device.read(t);
    station::StationInput in;
    in.t = t;
    in.X_MH = h.X_MH;
    in.V_H = h.V_H;
    in.tau_H = h.tau_H;
    in.feedback = have_fb ? &latest_fb : nullptr;
    in.feedback_received_t = fb_received_t;
    in.vehicle_state = have_state ? &latest_state : nullptr;
    in.command = to_command(device.button(t));
    in.intended_axis = device.intended_axis(t);  // the simulated operator's intent (ground truth)
    const station::StationOutput& out = core.step(in);

    device.write(t, out.tau_fb_M);
    device.notify_armed(t, core.armed());
    if (core.armed() && !was_armed) ++arms;
    was_armed = core.armed();
    reference_out.offer(out.reference);

    if (fresh_fb && out.round_trip >= 0) rtt_us.add(out.round_trip * 1e6);
    if (have_fb) {
      const double f = Eigen::Map<const math::Vec3>(latest_fb.wrench_ext_S.data()).norm();
      if (f > max_contact_force) max_contact_force = f;
    }
    const int axis = in.intended_axis;

    const std::int64_t now = tick.now_ns;
    slog.record(ch_ref, out.reference, now, out.reference.header.stamp_ns);
    slog.pose(ch_handle, now, h.X_MH);
    slog.twist(ch_handle_twist, now, h.V_H);
    slog.wrench(ch_human, now, h.tau_H);
    slog.wrench(ch_human_act, now, h.tau_H_act);
    slog.wrench(ch_fb_total, now, out.tau_fb_M);
    slog.wrench(ch_fb_ext, now, out.fb.interaction_M);
    log::signals::ModeSignal mode{now, static_cast<std::uint8_t>(out.mode), out.reference.anchor_id};
    slog.record(ch_mode, mode, now, now);
    if (cfg.core.passivity.mode != passivity::Mode::kOff)
      slog.twist(ch_passivity, now,
                 (math::Vec6() << out.passivity.power_W, out.passivity.observed_J, out.passivity.damping,
                  out.passivity_port.dissipated_J, out.passivity_port.energy_in_J, out.passivity_port.energy_out_J)
                     .finished());
    if (tick.index % 20 == 0) {
      log::signals::Counters c;
      c.stamp_ns = now;
      c.values = {feedback_in.accepted(), feedback_in.rejected(), state_in.accepted(), state_in.rejected(),
                  feedback_in.events().deadline_missed.load(), static_cast<std::uint64_t>(axis + 1),
                  core.armed() ? 1u : 0u, static_cast<std::uint64_t>(out.status)};
      slog.record(ch_counters, c, now, now);
    }

    const double elapsed = t - t_start;
    if (run_cfg.duration_s > 0 ? elapsed >= run_cfg.duration_s
                               : device.scenario_done(t) && device.scenario_time(t) > scenario_len + 1.0)
      done.store(true);
  });

  std::printf("station: vehicle %u, %s domain %u, scenario '%s' (%.1f s), %s\n", id,
              transport::to_string(cfg.common.dds.vendor).c_str(), cfg.common.dds.domain_id,
              scenario.name.c_str(), scenario_len, slog.status().c_str());
  std::fflush(stdout);
  while (!done.load() && !service::stop_requested()) std::this_thread::sleep_for(5ms);
  loop.stop();
  // Leave the vehicle in hold before going: one last hold reference, logged like the others
  // (the loop thread, the recorder's producer, has stopped: this thread takes over).
  station::StationInput last;
  last.t = runtime::monotonic_ns() * 1e-9;
  last.command = station::OperatorCommand::kDisarm;
  const msgs::Reference& hold = core.step(last).reference;
  reference_out.offer(hold);
  slog.record(ch_ref, hold, runtime::monotonic_ns(), hold.header.stamp_ns);
  std::this_thread::sleep_for(20ms);
  publisher.stop();
  slog.close();

  const auto& s = loop.stats();
  std::printf("station: loop %s\n", s.summary().c_str());
  std::printf("station: rtt_us n=%llu p50=%.0f p99=%.0f max=%.0f\n",
              static_cast<unsigned long long>(rtt_us.count()), rtt_us.percentile(0.5),
              rtt_us.percentile(0.99), rtt_us.max());
  std::printf("station: feedback %s\n", feedback_in.summary().c_str());
  std::printf("station: state %s\n", state_in.summary().c_str());
  std::printf("station: writer sessions feedback=%llu state=%llu\n",
              static_cast<unsigned long long>(feedback_in.writer_sessions()),
              static_cast<unsigned long long>(state_in.writer_sessions()));
  std::printf("station: references sent=%llu, arms=%llu, feedback deadline_missed=%llu, max |f_contact|=%.2f N\n",
              static_cast<unsigned long long>(reference_out.published()),
              static_cast<unsigned long long>(arms),
              static_cast<unsigned long long>(feedback_in.events().deadline_missed.load()), max_contact_force);
  static const char* kAxes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const auto& coupling = core.coupling().summary();
  std::printf("station: off-axis coupling ratio per intended axis (mean over segments):");
  for (int a = 0; a < 6; ++a)
    if (coupling.axis(a).segments) std::printf(" %s=%.3f", kAxes[a], coupling.axis(a).ratio_all_mean);
  std::printf(" | mean=%.3f", coupling.mean_ratio_all());
  std::printf("\nstation: link reference %s\n", service::link_summary(reference_out.link_counters()).c_str());
  std::printf("station: resources %s\n",
              service::resource_summary(runtime::monotonic_ns() * 1e-9 - t_start).c_str());
  std::printf("station: %s\n", slog.status().c_str());
  return service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  service::CommandLine cli;
  service::StationConfig cfg;
  try {
    cli = service::parse_command_line(argc, argv);
    if (cli.help) {
      std::fputs(service::usage("teleop-station", kWhat).c_str(), stdout);
      return service::kExitOk;
    }
    cfg = service::load_station_config(cli);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-station: %s\n", e.what());
    return service::kExitBadConfig;
  }
  service::install_stop_handler();
  try {
    return run(cfg);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "teleop-station: %s\n", e.what());
    return service::kExitBadConfig;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-station: %s\n", e.what());
    return service::kExitRuntimeFailure;
  }
}
