#include "station_node.hpp"

#include "foxglove_scene.hpp"
#include "transport/transport.hpp"

namespace teleop::service {

// The station's recorded channels (topic names are part of the log format: tools read them).
struct StationNode::Channels {
  log::ChannelId<msgs::Reference> reference;
  log::ChannelId<msgs::Feedback> feedback;
  log::ChannelId<msgs::VehicleState> state;
  log::ChannelId<log::signals::Pose> handle;
  log::ChannelId<log::signals::Twist> handle_twist;
  log::ChannelId<log::signals::Wrench> human, human_active, fb_total, fb_interaction;
  log::ChannelId<log::signals::ModeSignal> mode;
  log::ChannelId<log::signals::StationPassivity> passivity;
  log::ChannelId<log::signals::StationCounters> counters;
  log::ChannelId<log::signals::RoundTrip> round_trip;
  log::ChannelId<log::foxglove::FrameTransforms> tf;  // M -> H, for the 3D panel

  Channels(SessionLog& log, std::uint32_t id) {
    reference = log.channel<msgs::Reference>(transport::topic_name(id, "reference") + "/sent");
    feedback = log.channel<msgs::Feedback>(transport::topic_name(id, "feedback") + "/received");
    state = log.channel<msgs::VehicleState>(transport::topic_name(id, "vehicle_state") + "/received");
    handle = log.channel<log::signals::Pose>("station/handle_pose_M", {{"frame", "M"}});
    handle_twist = log.channel<log::signals::Twist>("station/handle_twist_H", {{"frame", "H"}});
    human = log.channel<log::signals::Wrench>("station/human_wrench_H", {{"frame", "H"}});
    human_active = log.channel<log::signals::Wrench>("station/human_active_wrench_H", {{"frame", "H"}});
    fb_total = log.channel<log::signals::Wrench>("station/feedback_total_M", {{"frame", "M"}});
    fb_interaction = log.channel<log::signals::Wrench>("station/feedback_interaction_M", {{"frame", "M"}});
    mode = log.channel<log::signals::ModeSignal>("station/mode");
    passivity = log.channel<log::signals::StationPassivity>("station/passivity");
    counters = log.channel<log::signals::StationCounters>("station/counters");
    round_trip = log.channel<log::signals::RoundTrip>("station/round_trip");
    tf = log.channel<log::foxglove::FrameTransforms>("station/tf");
  }
};

namespace {

station::OperatorCommand to_command(devices::DeviceButton b) {
  switch (b) {
    case devices::DeviceButton::kArm: return station::OperatorCommand::kArm;
    case devices::DeviceButton::kDisarm: return station::OperatorCommand::kDisarm;
    case devices::DeviceButton::kNone: break;
  }
  return station::OperatorCommand::kNone;
}

// A device that renders no force runs the station unilaterally: no interaction feedback.
StationConfig for_device(StationConfig c, const devices::HapticDevice& device) {
  if (!device.report().renders_force) c.core.feedback.interaction_enabled = false;
  return c;
}

}  // namespace

StationNode::StationNode(const StationConfig& config, std::unique_ptr<devices::HapticDevice> device,
                         StationPorts ports)
    : config_(for_device(config, *device)),
      device_(std::move(device)),
      ports_(ports),
      core_(config_.core),
      log_(config.common.run.log, config.common.live, "station", config.common.record),
      ch_(std::make_unique<Channels>(log_, config.common.run.vehicle_id)) {}

StationNode::~StationNode() = default;

void StationNode::drain() {
  fresh_fb_ = false;
  for (runtime::Received<msgs::Feedback> r; ports_.feedback->pop(r);) {
    latest_fb_ = r.sample;
    fb_received_t_ = r.received_ns * 1e-9;
    have_fb_ = fresh_fb_ = true;
    log_.record(ch_->feedback, r.sample, r.received_ns, r.sample.header.stamp_ns);
  }
  for (runtime::Received<msgs::VehicleState> r; ports_.state->pop(r);) {
    latest_state_ = r.sample;
    have_state_ = true;
    log_.record(ch_->state, r.sample, r.received_ns, r.sample.header.stamp_ns);
  }
}

station::StationInput StationNode::input(double t, const devices::HandleReading& h) {
  station::StationInput in;
  in.t = t;
  in.X_MH = h.X_MH;
  in.V_H = h.V_H;
  in.tau_H = h.tau_H;
  in.feedback = have_fb_ ? &latest_fb_ : nullptr;
  in.feedback_received_t = fb_received_t_;
  in.vehicle_state = have_state_ ? &latest_state_ : nullptr;
  // A faulty or silent device commands nothing: the station disarms and sends hold.
  in.command = h.ok ? to_command(device_->button(t)) : station::OperatorCommand::kDisarm;
  in.intended_axis = device_->intended_axis(t);
  return in;
}

void StationNode::cycle(std::int64_t now_ns) {
  if (start_ns_ < 0) start_ns_ = now_ns;
  const double t = now_ns * 1e-9;
  drain();
  handle_ = device_->read(t);
  health_.note(handle_.ok);
  const station::StationOutput& out = core_.step(input(t, handle_));
  out_ = &out;
  device_->write(t, handle_.ok ? out.tau_fb_M : math::Wrench::Zero());
  device_->on_armed(t, core_.armed());
  if (core_.armed() && !was_armed_) ++arms_;
  was_armed_ = core_.armed();
  note_arming(now_ns, out);
  ports_.reference->offer(out.reference);
  if (fresh_fb_ && out.round_trip >= 0) rtt_us_.add(out.round_trip * 1e6);
  if (core_.armed() && out.delay.has_estimate) min_scale_armed_ = std::min(min_scale_armed_, out.delay.scale);
  if (have_fb_) max_contact_force_ = std::max(max_contact_force_, Eigen::Map<const math::Vec3>(latest_fb_.wrench_ext_S.data()).norm());
  record(now_ns, out);
  ++cycles_;
}

void StationNode::note_arming(std::int64_t now_ns, const station::StationOutput& out) {
  const double since_start = (now_ns - start_ns_) * 1e-9;
  const auto first = [&](double& at, bool now) {
    if (at < 0 && now) at = since_start;
  };
  first(arming_.first_request_s, core_.arm_pending() || core_.armed());
  first(arming_.first_arm_s, core_.armed());
  first(arming_.first_track_s, core_.vehicle_tracking());
  if (out.status == station::StationStatus::kWaitingForEcho) ++arming_.cycles_waiting_for_echo;
  status_.store(static_cast<std::uint8_t>(out.status), std::memory_order_relaxed);
}

void StationNode::record(std::int64_t now, const station::StationOutput& out) {
  log_.record(ch_->reference, out.reference, now, out.reference.header.stamp_ns);
  log_.pose(ch_->handle, now, handle_.X_MH);
  log_.twist(ch_->handle_twist, now, handle_.V_H);
  log_.wrench(ch_->human, now, handle_.tau_H);
  log_.wrench(ch_->human_active, now, handle_.tau_H_act);
  log_.wrench(ch_->fb_total, now, out.tau_fb_M);
  log_.wrench(ch_->fb_interaction, now, out.fb.interaction_M);
  const log::signals::ModeSignal mode{now, static_cast<std::uint8_t>(out.mode), out.reference.anchor_id};
  log_.record(ch_->mode, mode, now, now);
  if (config_.core.passivity.mode != passivity::Mode::kOff) {
    const log::signals::StationPassivity p{now, passivity_signal(out.passivity, out.passivity_port)};
    log_.record(ch_->passivity, p, now, now);
  }
  if (fresh_fb_ && out.round_trip >= 0)
    log_.record(ch_->round_trip,
                log::signals::RoundTrip{now, out.round_trip, latest_fb_.echo_held_ns * 1e-9, out.delay.rtt_est_s,
                                        out.delay.scale},
                now, now);
  if (cycles_ % 10 == 0) {
    log::foxglove::FrameTransforms t;
    scene::add_transform(t, scene::frame_transform(now, "M", "H", handle_.X_MH));
    log_.record(ch_->tf, t, now, now);
  }
  if (cycles_ % 20 == 0) record_counters(now, out);
}

void StationNode::record_counters(std::int64_t now, const station::StationOutput& out) {
  const runtime::InboxCounts fb = ports_.feedback->counts(), st = ports_.state->counts();
  const log::signals::StationCounters c{now,
                                        fb.accepted(),
                                        fb.rejected(),
                                        st.accepted(),
                                        st.rejected(),
                                        fb.deadline_missed,
                                        static_cast<std::uint64_t>(device_->intended_axis(now * 1e-9) + 2),
                                        core_.armed() ? 1u : 0u,
                                        static_cast<std::uint64_t>(out.status)};
  log_.record(ch_->counters, c, now, now);
}

std::optional<math::Vec3> StationNode::tool_r_ST_S() const {
  if (!have_state_) return std::nullopt;
  return math::Vec3(latest_state_.r_ST_S[0], latest_state_.r_ST_S[1], latest_state_.r_ST_S[2]);
}

bool StationNode::finished(std::int64_t now_ns) const {
  const double duration = config_.common.run.duration_s;
  if (duration > 0) return start_ns_ >= 0 && (now_ns - start_ns_) * 1e-9 >= duration;
  return device_->finished(now_ns * 1e-9);
}

void StationNode::stop(std::int64_t now_ns) {
  station::StationInput last;
  last.t = now_ns * 1e-9;
  last.command = station::OperatorCommand::kDisarm;
  const msgs::Reference& hold = core_.step(last).reference;
  ports_.reference->offer(hold);
  log_.record(ch_->reference, hold, now_ns, hold.header.stamp_ns);
  // As the vehicle: what was accepted after the last cycle is logged, then nothing more.
  ports_.feedback->close();
  ports_.state->close();
  drain();
  log_.close();
  recording_ = log_.status();
}

std::string StationNode::take_notice() {
  std::string device = health_.take_notice("station: device fault: sending hold, feedback off",
                                           "station: the device reads again; re-arm to continue");
  if (!device.empty()) return device;
  // Once per start of a wait for the echo: why the station does not arm.
  const std::uint8_t status = status_.load(std::memory_order_relaxed);
  const auto waiting = static_cast<std::uint8_t>(station::StationStatus::kWaitingForEcho);
  const bool starts = status == waiting && reported_status_ != waiting;
  reported_status_ = status;
  return starts ? "station: holding: the vehicle does not echo the station's references (the link to "
                  "the vehicle may be down or one-way); arming when it does"
                : "";
}

StationSummary StationNode::summary(const LoopSummary& loop, double wall_s) const {
  StationSummary s;
  s.vehicle_id = config_.common.run.vehicle_id;
  s.loop = loop;
  s.rtt_us = quantiles_of(rtt_us_);
  s.feedback = ports_.feedback->counts();
  s.state = ports_.state->counts();
  s.references_sent = ports_.reference->published();
  s.arms = arms_;
  s.arming = arming_;
  // The last cycle's (stop() steps the core once more, to disarm).
  s.arming.status = station::to_string(static_cast<station::StationStatus>(status_.load()));
  s.device_faults = health_.faults();
  s.max_contact_force_N = max_contact_force_;
  if (const auto tool = tool_r_ST_S()) {
    s.tool_known = true;
    for (int i = 0; i < 3; ++i) s.tool_r_ST_S[i] = (*tool)[i];
  }
  const auto& coupling = core_.coupling().summary();
  for (int a = 0; a < 6; ++a)
    if (coupling.axis(a).segments) s.coupling_ratio[a] = coupling.axis(a).ratio_all_mean;
  s.coupling_mean = coupling.mean_ratio_all();
  const station::DelayScalingState& delay = core_.last_output().delay;
  s.delay_scaling = {config_.core.delay_scaling.enabled, delay.rtt_est_s, delay.scale, min_scale_armed_, delay.rejected};
  s.link_reference = ports_.reference->link_counters();
  s.device = device_->report();
  s.device.faults = s.device_faults;
  s.resources = process_resources(wall_s);
  s.recording = recording_.empty() ? log_.status() : recording_;
  return s;
}

}  // namespace teleop::service
