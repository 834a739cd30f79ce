#include "vehicle_node.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "foxglove_scene.hpp"
#include "log/message_sink.hpp"
#include "transport/transport.hpp"

namespace teleop::service {

struct VehicleNode::Channels {
  log::ChannelId<msgs::Reference> reference;
  log::ChannelId<msgs::Feedback> feedback;
  log::ChannelId<msgs::VehicleState> state;
  log::ChannelId<log::signals::Pose> pose, reference_pose;
  log::ChannelId<log::signals::Twist> twist, error_twist;
  log::ChannelId<log::signals::PoseError> error;
  log::ChannelId<log::signals::VehiclePassivity> passivity;
  log::ChannelId<log::signals::Wrench> contact, control;
  log::ChannelId<log::signals::ModeSignal> mode;
  // Foxglove-native, for the 3D panel (docs/live.md).
  log::ChannelId<log::foxglove::FrameTransforms> tf;
  log::ChannelId<log::foxglove::SceneUpdate> arrow, structure, tool;
  std::vector<std::string> structure_ids;  // one entity per shape of the structure: "structure<k>"
  // One thrust arrow per tilt arm, if the platform knows its actuators (the MuJoCo vehicle).
  std::array<log::ChannelId<log::foxglove::SceneUpdate>, devices::PlatformActuators::kMaxArms> rotors{};
  int rotor_count = 0;

  Channels(SessionLog& log, std::uint32_t id) {
    reference = log.channel<msgs::Reference>(transport::topic_name(id, "reference") + "/received");
    feedback = log.channel<msgs::Feedback>(transport::topic_name(id, "feedback") + "/sent");
    state = log.channel<msgs::VehicleState>(transport::topic_name(id, "vehicle_state") + "/sent");
    pose = log.channel<log::signals::Pose>("vehicle/pose_W", {{"frame", "W"}});
    twist = log.channel<log::signals::Twist>("vehicle/twist", {{"frame", "v in W, w in S"}});
    reference_pose = log.channel<log::signals::Pose>("vehicle/reference_pose_W", {{"frame", "W"}});
    contact = log.channel<log::signals::Wrench>("vehicle/wrench_ext_S", {{"frame", "S at CoM"}});
    control = log.channel<log::signals::Wrench>("vehicle/control_wrench_S", {{"frame", "S at CoM"}});
    error = log.channel<log::signals::PoseError>("vehicle/tracking_error_pose_S", {{"frame", "S"}});
    error_twist = log.channel<log::signals::Twist>("vehicle/tracking_error_twist_S",
                                                   {{"frame", "S"}, {"fields", "e_v[3] m/s, e_w[3] rad/s"}});
    mode = log.channel<log::signals::ModeSignal>("vehicle/mode");
    passivity = log.channel<log::signals::VehiclePassivity>("vehicle/passivity");
    tf = log.channel<log::foxglove::FrameTransforms>("vehicle/tf");
    arrow = log.channel<log::foxglove::SceneUpdate>("vehicle/scene/contact_force");
    // Latched: recorded once per session (again when it changes); the live view hands it to
    // later subscribers.
    structure = log.channel<log::foxglove::SceneUpdate>("vehicle/scene/structure",
                                                        {{log::kLatchingKey, log::kLatchingOn}});
    tool = log.channel<log::foxglove::SceneUpdate>("vehicle/scene/tool");
  }
  void name_structure(std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) structure_ids.push_back("structure" + std::to_string(k));
  }
  void add_rotors(SessionLog& log, int n) {
    rotor_count = std::min(n, devices::PlatformActuators::kMaxArms);
    for (int k = 0; k < rotor_count; ++k)
      rotors[k] = log.channel<log::foxglove::SceneUpdate>("vehicle/scene/rotor" + std::to_string(k));
  }
};

VehicleNode::VehicleNode(const VehicleConfig& config, std::unique_ptr<devices::VehiclePlatform> platform,
                         VehiclePorts ports)
    : config_(config),
      platform_(std::move(platform)),
      ports_(ports),
      core_(config.core),
      log_(config.common.run.log, config.common.live, "vehicle", config.common.record),
      ch_(std::make_unique<Channels>(log_, config.common.run.vehicle_id)),
      scene_(platform_->scene()),
      state_every_(static_cast<std::uint64_t>(
          std::max(1.0, std::round(config.common.realtime.rate_hz / config.state_rate_hz)))) {
  if (const auto a = platform_->actuators()) ch_->add_rotors(log_, a->arms);
  if (scene_) ch_->name_structure(scene_->structure.size());
}

VehicleNode::~VehicleNode() = default;

void VehicleNode::drain() {
  for (runtime::Received<msgs::Reference> r; ports_.reference->pop(r);) {
    latest_ref_ = r.sample;
    ref_received_t_ = r.received_ns * 1e-9;
    have_ref_ = true;
    core_.note_reference_valid();
    log_.record(ch_->reference, r.sample, r.received_ns, r.sample.header.stamp_ns);
  }
  const runtime::InboxCounts c = ports_.reference->counts();
  for (; counted_rejects_ < c.rejected(); ++counted_rejects_) core_.note_reference_rejected();
  for (; counted_deadlines_ < c.deadline_missed; ++counted_deadlines_) core_.note_deadline_missed();
}

vehicle::VehicleInput VehicleNode::input(double t) const {
  vehicle::VehicleInput in;
  in.t = t;
  in.reference = have_ref_ ? &latest_ref_ : nullptr;
  in.reference_received_t = ref_received_t_;
  in.state.X_WS = reading_.X_WS;
  in.state.v_W = reading_.v_W;
  in.state.w_S = reading_.w_S;
  in.wrench_ext_S = reading_.wrench_ext_S;
  in.in_contact = reading_.in_contact;
  in.platform_ok = reading_.ok;
  if (scene_) in.r_ST_S = scene_->r_ST_S;
  return in;
}

void VehicleNode::cycle(std::int64_t now_ns) {
  if (start_ns_ < 0) start_ns_ = now_ns;
  const double t = now_ns * 1e-9;
  drain();
  reading_ = platform_->read(t);
  health_.note(reading_.ok);
  const vehicle::VehicleOutput& out = core_.step(input(t));
  out_ = &out;
  devices::PlatformCommand cmd;
  cmd.u_S = out.u_S;
  cmd.error = out.error;
  cmd.X_WSref = out.X_WSref;
  cmd.v_ref_W = out.v_ref_W;
  cmd.w_ref_Sref = out.w_ref_Sref;
  platform_->write(t, cmd);
  ports_.feedback->offer(out.feedback);
  const bool send_state = cycles_ % state_every_ == 0;
  if (send_state) ports_.state->offer(out.vehicle_state);
  track_extremes(out);
  record(now_ns, out, send_state);
  ++cycles_;
}

void VehicleNode::track_extremes(const vehicle::VehicleOutput& out) {
  if (out.mode == msgs::Mode::kHold && last_mode_ == msgs::Mode::kTrack) ++holds_;
  last_mode_ = out.mode;
  max_contact_force_ = std::max(max_contact_force_, reading_.wrench_ext_S.head<3>().norm());
  if (reading_.in_contact) {
    // Pitch of S in W (rotation about y, ZYX angles) [rad].
    const double pitch = std::asin(std::clamp(-reading_.X_WS.R(2, 0), -1.0, 1.0));
    max_pitch_rad_ = std::max(max_pitch_rad_, std::abs(pitch));
    max_attitude_error_rad_ = std::max(max_attitude_error_rad_, out.error.pose().tail<3>().norm());
  }
  passivity_port_ = out.passivity_port;
  passivity_drift_ = out.passivity_drift;
}

void VehicleNode::record(std::int64_t now, const vehicle::VehicleOutput& out, bool sent_state) {
  log_.record(ch_->feedback, out.feedback, now, out.feedback.header.stamp_ns);
  if (sent_state) log_.record(ch_->state, out.vehicle_state, now, out.vehicle_state.header.stamp_ns);
  log_.pose(ch_->pose, now, reading_.X_WS);
  log_.twist(ch_->twist, now, (math::Vec6() << reading_.v_W, reading_.w_S).finished());
  log_.pose(ch_->reference_pose, now, out.X_WSref);
  log_.wrench(ch_->contact, now, reading_.wrench_ext_S);
  log_.wrench(ch_->control, now, out.u_S);
  log_.pose_error(ch_->error, now, out.error.pose());
  log_.twist(ch_->error_twist, now, out.error.twist());
  const log::signals::ModeSignal mode{now, static_cast<std::uint8_t>(out.mode), core_.anchor_id()};
  log_.record(ch_->mode, mode, now, now);
  if (config_.core.passivity.mode != passivity::Mode::kOff) {
    const log::signals::VehiclePassivity p{now,
                                           passivity_signal(out.passivity, out.passivity_port),
                                           out.passivity_drift.drift_S.head<3>().norm()};
    log_.record(ch_->passivity, p, now, now);
  }
  record_scene(now, out);
}

// The 3D view: frames at 100 Hz, the contact force at 50 Hz, the tool at 1 Hz, the structure's
// shapes once (structure_changed_: at the first cycle, and whenever the scene is replaced).
void VehicleNode::record_scene(std::int64_t now, const vehicle::VehicleOutput& out) {
  const math::Vec3 r_ST_S = scene_ ? scene_->r_ST_S : math::Vec3::Zero();
  if (cycles_ % 10 == 0) {
    log::foxglove::FrameTransforms t;
    math::SE3 X_S_tip;
    X_S_tip.p = r_ST_S;
    scene::add_transform(t, scene::frame_transform(now, "W", "S", reading_.X_WS));
    scene::add_transform(t, scene::frame_transform(now, "W", "Sref", out.X_WSref));
    scene::add_transform(t, scene::frame_transform(now, "S", "tip", X_S_tip));
    log_.record(ch_->tf, t, now, now);
  }
  // The force the tool exerts on the structure (the reaction of the measured contact wrench).
  if (cycles_ % 20 == 0)
    log_.record(ch_->arrow, scene::wrench_arrow(now, r_ST_S, -reading_.wrench_ext_S.head<3>()), now, now);
  // The rotor arms' thrusts (their tilts are the arrows' directions), 10 Hz, 0.01 m/N.
  static constexpr std::array<std::string_view, devices::PlatformActuators::kMaxArms> kRotorIds = {
      "rotor0", "rotor1", "rotor2", "rotor3", "rotor4", "rotor5"};
  if (ch_->rotor_count > 0 && cycles_ % 100 == 0) {
    if (const auto a = platform_->actuators())
      for (int k = 0; k < std::min(ch_->rotor_count, a->arms); ++k)
        log_.record(ch_->rotors[k], scene::thrust_arrow(now, kRotorIds[k], a->p_S[k], a->thrust_S[k]), now, now);
  }
  if (scene_ && structure_changed_) {
    for (std::size_t k = 0; k < scene_->structure.size(); ++k)
      log_.record(ch_->structure, scene::structure_shape(now, ch_->structure_ids[k], scene_->structure[k]), now, now);
    structure_changed_ = false;
  }
  if (scene_ && cycles_ % 1000 == 0) log_.record(ch_->tool, scene::tool_rod(now, r_ST_S), now, now);
}

bool VehicleNode::finished(std::int64_t now_ns) const {
  const double duration = config_.common.run.duration_s;
  return duration > 0 && start_ns_ >= 0 && (now_ns - start_ns_) * 1e-9 >= duration;
}

void VehicleNode::stop(std::int64_t) {
  // What was accepted after the last cycle is logged too, so the exit summary's counts and
  // the log agree: nothing is received any more after close().
  ports_.reference->close();
  drain();
  log_.close();
  recording_ = log_.status();
}

std::string VehicleNode::take_notice() {
  return health_.take_notice("vehicle: platform fault: holding",
                             "vehicle: the platform reads again; holding until the station re-arms");
}

VehicleSummary VehicleNode::summary(const LoopSummary& loop, double wall_s) const {
  VehicleSummary s;
  s.vehicle_id = config_.common.run.vehicle_id;
  s.loop = loop;
  s.reference = ports_.reference->counts();
  s.tracking = core_.mode() == msgs::Mode::kTrack;
  s.anchor = core_.anchor_id();
  s.holds = holds_;
  s.reference_timeouts = core_.reference_timeouts();
  s.platform_faults = health_.faults();
  s.max_contact_force_N = max_contact_force_;
  s.max_pitch_in_contact_deg = max_pitch_rad_ * 180.0 / M_PI;
  s.max_attitude_error_in_contact_deg = max_attitude_error_rad_ * 180.0 / M_PI;
  s.passivity_on = config_.core.passivity.mode != passivity::Mode::kOff;
  s.passivity_dissipated_J = passivity_port_.dissipated_J;
  s.passivity_max_drift_m = passivity_drift_.max_drift_m;
  s.passivity_max_drift_rad = passivity_drift_.max_drift_rad;
  s.feedback_sent = ports_.feedback->published();
  s.state_sent = ports_.state->published();
  s.link_feedback = ports_.feedback->link_counters();
  s.platform = platform_->report();
  s.platform.faults = s.platform_faults;
  s.resources = process_resources(wall_s);
  s.recording = recording_.empty() ? log_.status() : recording_;
  return s;
}

}  // namespace teleop::service
