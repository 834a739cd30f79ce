// teleop-vehicle: the aerial robot's companion computer. Tracks the station's references with
// the impedance controller (eq. 3-7), measures the contact wrench at the tool and sends it
// back (eq. 12) with an echo of the last reference for in-band round-trip measurement, plus
// the vehicle state at a lower rate. Holds its pose when references stop.
//
//   teleop-vehicle --config deploy/config/vehicle.yaml [--vendor cyclonedds] ...
#include <cstdio>
#include <thread>

#include "devices/simulated_vehicle.hpp"
#include "runtime/dds_bridge.hpp"
#include "link_summary.hpp"
#include "session_log.hpp"
#include "vehicle_config.hpp"

using namespace teleop;
using namespace std::chrono_literals;

namespace {

const char* kWhat =
    "The vehicle service: OMAV under impedance control + contact world + F/T sensor. Starts in\n"
    "hold, tracks the station's Reference once armed, holds within 100 ms of the last valid one.";

int run(const service::VehicleConfig& cfg) {
  const auto& run_cfg = cfg.common.run;
  auto participant = transport::make_participant(cfg.common.dds);
  const std::uint32_t id = run_cfg.vehicle_id;
  runtime::Doorbell bell;
  runtime::Outbox<msgs::Feedback> feedback_out(*participant, transport::topic_name(id, "feedback"),
                                               cfg.feedback_qos, bell, cfg.link.for_stream("feedback"),
                                               {cfg.link.release_priority});
  runtime::Outbox<msgs::VehicleState> state_out(*participant, transport::topic_name(id, "vehicle_state"),
                                                cfg.state_qos, bell, cfg.link.for_stream("vehicle_state"),
                                                {cfg.link.release_priority});
  runtime::Inbox<msgs::Reference, safety::ReferenceLimits> reference_in(
      *participant, transport::topic_name(id, "reference"), cfg.reference_qos, id, cfg.reference_limits,
      cfg.writer_handover_ns);
  runtime::PublisherThread publisher(bell);
  publisher.add(feedback_out);
  publisher.add(state_out);

  devices::SimulatedVehicle platform(cfg.platform);
  vehicle::VehicleCore core(cfg.core);

  service::SessionLog slog(run_cfg.log);
  const auto ch_ref = slog.channel<msgs::Reference>(transport::topic_name(id, "reference") + "/received");
  const auto ch_fb = slog.channel<msgs::Feedback>(transport::topic_name(id, "feedback") + "/sent");
  const auto ch_state = slog.channel<msgs::VehicleState>(transport::topic_name(id, "vehicle_state") + "/sent");
  const auto ch_pose = slog.channel<log::signals::Pose>("vehicle/pose_W", {{"frame", "W"}});
  const auto ch_twist = slog.channel<log::signals::Twist>("vehicle/twist", {{"frame", "v in W, w in S"}});
  const auto ch_ref_pose = slog.channel<log::signals::Pose>("vehicle/reference_pose_W", {{"frame", "W"}});
  const auto ch_contact = slog.channel<log::signals::Wrench>("vehicle/contact_wrench_S", {{"frame", "S at CoM"}});
  const auto ch_control = slog.channel<log::signals::Wrench>("vehicle/control_wrench_S", {{"frame", "S at CoM"}});
  const auto ch_error = slog.channel<log::signals::Twist>(
      "vehicle/tracking_error_pose_S", {{"frame", "S"}, {"fields", "e_p[3] m, e_R[3] rad"}});
  const auto ch_error_twist = slog.channel<log::signals::Twist>(
      "vehicle/tracking_error_twist_S", {{"frame", "S"}, {"fields", "e_v[3] m/s, e_w[3] rad/s"}});
  const auto ch_mode = slog.channel<log::signals::ModeSignal>("vehicle/mode");
  const auto ch_passivity = slog.channel<log::signals::Twist>(
      "vehicle/passivity", {{"fields", "power_W, observed_J, damping, dissipated_J, energy_in_J, drift_m"}});

  msgs::Reference latest_ref;
  bool have_ref = false;
  double ref_received_t = 0.0;
  std::uint64_t counted_rejects = 0, counted_deadlines = 0;
  std::uint64_t holds = 0;
  msgs::Mode last_mode = msgs::Mode::kHold;
  double max_contact_force = 0.0;
  vehicle::VehicleOutput passivity_last;  // passivity totals of the last step, for the summary
  std::atomic<bool> done{false};
  const double t_start = runtime::monotonic_ns() * 1e-9;
  const auto state_every = static_cast<std::uint64_t>(
      std::max(1.0, std::round(cfg.common.realtime.rate_hz / cfg.state_rate_hz)));

  runtime::RealtimeLoop loop(cfg.common.realtime);
  publisher.start();
  loop.start([&](const runtime::Tick& tick) {
    const double t = tick.now_ns * 1e-9;
    reference_in.drain([&](const runtime::Received<msgs::Reference>& r) {
      latest_ref = r.sample;
      ref_received_t = r.received_ns * 1e-9;
      have_ref = true;
      core.note_reference_valid();
      slog.record(ch_ref, r.sample, r.received_ns, r.sample.header.stamp_ns);
    });
    for (const std::uint64_t rejected = reference_in.rejected(); counted_rejects < rejected; ++counted_rejects)
      core.note_reference_rejected();
    for (const std::uint64_t missed = reference_in.events().deadline_missed.load(); counted_deadlines < missed;
         ++counted_deadlines)
      core.note_deadline_missed();

    const devices::PlatformReading m = platform.read(t);
    vehicle::VehicleInput in;
    in.t = t;
    in.reference = have_ref ? &latest_ref : nullptr;
    in.reference_received_t = ref_received_t;
    in.state.X_WS = m.X_WS;
    in.state.v_W = m.v_W;
    in.state.w_S = m.w_S;
    in.wrench_ext_S = m.wrench_ext_S;
    in.in_contact = m.in_contact;
    const vehicle::VehicleOutput& out = core.step(in);

    devices::PlatformCommand cmd;
    cmd.u_S = out.u_S;
    cmd.error = out.error;
    cmd.X_WSref = out.X_WSref;
    cmd.v_ref_W = out.v_ref_W;
    cmd.w_ref_S = out.w_ref_S;
    platform.write(t, cmd);
    feedback_out.offer(out.feedback);
    const bool send_state = tick.index % state_every == 0;
    if (send_state) state_out.offer(out.vehicle_state);
    if (out.mode == msgs::Mode::kHold && last_mode == msgs::Mode::kTrack) ++holds;
    last_mode = out.mode;
    const double f = m.wrench_ext_S.head<3>().norm();
    if (f > max_contact_force) max_contact_force = f;

    const std::int64_t now = tick.now_ns;
    slog.record(ch_fb, out.feedback, now, out.feedback.header.stamp_ns);
    if (send_state) slog.record(ch_state, out.vehicle_state, now, out.vehicle_state.header.stamp_ns);
    slog.pose(ch_pose, now, m.X_WS);
    slog.twist(ch_twist, now, (math::Vec6() << m.v_W, m.w_S).finished());
    slog.pose(ch_ref_pose, now, out.X_WSref);
    slog.wrench(ch_contact, now, m.wrench_ext_S);
    slog.wrench(ch_control, now, out.u_S);
    slog.twist(ch_error, now, out.error.pose());
    slog.twist(ch_error_twist, now, out.error.twist());
    log::signals::ModeSignal mode{now, static_cast<std::uint8_t>(out.mode), core.anchor_id()};
    slog.record(ch_mode, mode, now, now);
    if (cfg.core.passivity.mode != passivity::Mode::kOff) {
      passivity_last.passivity_port = out.passivity_port;
      passivity_last.passivity_drift = out.passivity_drift;
    }
    if (cfg.core.passivity.mode != passivity::Mode::kOff)
      slog.twist(ch_passivity, now,
                 (math::Vec6() << out.passivity.power_W, out.passivity.observed_J, out.passivity.damping,
                  out.passivity_port.dissipated_J, out.passivity_port.energy_in_J,
                  out.passivity_drift.drift_S.head<3>().norm())
                     .finished());

    if (run_cfg.duration_s > 0 && t - t_start >= run_cfg.duration_s) done.store(true);
  });

  std::printf("vehicle: vehicle %u, %s domain %u, %s, %s\n", id,
              transport::to_string(cfg.common.dds.vendor).c_str(), cfg.common.dds.domain_id,
              cfg.platform.wall ? "wall in the world" : "free flight", slog.status().c_str());
  std::fflush(stdout);
  while (!done.load() && !service::stop_requested()) std::this_thread::sleep_for(5ms);
  loop.stop();
  publisher.stop();
  slog.close();

  std::printf("vehicle: loop %s\n", loop.stats().summary().c_str());
  std::printf("vehicle: reference %s\n", reference_in.summary().c_str());
  std::printf("vehicle: writer sessions reference=%llu\n",
              static_cast<unsigned long long>(reference_in.writer_sessions()));
  std::printf("vehicle: mode=%s anchor=%u holds=%llu reference_timeouts=%llu deadline_missed=%llu "
              "max |f_contact|=%.2f N\n",
              core.mode() == msgs::Mode::kTrack ? "track" : "hold", core.anchor_id(),
              static_cast<unsigned long long>(holds), static_cast<unsigned long long>(core.reference_timeouts()),
              static_cast<unsigned long long>(counted_deadlines), max_contact_force);
  if (cfg.core.passivity.mode != passivity::Mode::kOff)
    std::printf("vehicle: passivity dissipated=%.3f J max drift=%.3f m %.3f rad\n",
                passivity_last.passivity_port.dissipated_J, passivity_last.passivity_drift.max_drift_m,
                passivity_last.passivity_drift.max_drift_rad);
  std::printf("vehicle: feedback sent=%llu state sent=%llu\n",
              static_cast<unsigned long long>(feedback_out.published()),
              static_cast<unsigned long long>(state_out.published()));
  std::printf("vehicle: link feedback %s\n", service::link_summary(feedback_out.link_counters()).c_str());
  std::printf("vehicle: resources %s\n",
              service::resource_summary(runtime::monotonic_ns() * 1e-9 - t_start).c_str());
  std::printf("vehicle: %s\n", slog.status().c_str());
  return service::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  service::CommandLine cli;
  service::VehicleConfig cfg;
  try {
    cli = service::parse_command_line(argc, argv);
    if (cli.help) {
      std::fputs(service::usage("teleop-vehicle", kWhat).c_str(), stdout);
      return service::kExitOk;
    }
    cfg = service::load_vehicle_config(cli);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-vehicle: %s\n", e.what());
    return service::kExitBadConfig;
  }
  service::install_stop_handler();
  try {
    return run(cfg);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teleop-vehicle: %s\n", e.what());
    return service::kExitRuntimeFailure;
  }
}
