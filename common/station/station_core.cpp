#include "station/station_core.hpp"

#include <algorithm>
#include <cmath>

namespace teleop::station {
namespace {

bool finite_pose(const SE3& X) { return X.R.allFinite() && X.p.allFinite(); }

// The reference pose the vehicle reports it holds: anchoring there, not at the pose it has
// reached, keeps the vehicle's reference continuous across a re-arm (the vehicle may still
// be settling onto its hold pose).
SE3 reference_pose_of(const msgs::VehicleState& vs) {
  SE3 X;
  X.p = math::Vec3(vs.p_WSref[0], vs.p_WSref[1], vs.p_WSref[2]);
  X.R = math::quat_from_wxyz(vs.q_WSref).normalized().toRotationMatrix();
  return X;
}

std::int64_t to_ns(double t) { return static_cast<std::int64_t>(std::llround(t * 1e9)); }

}  // namespace

StationCore::StationCore(const StationParams& params)
    : params_(params), decoupler_(params.decoupling), meter_(params.coupling_meter) {}

void StationCore::arm(const msgs::VehicleState& vs) {
  state_.armed = true;
  state_.command_gain = 0.0;
  state_.arm_pending = false;
  state_.vehicle_confirmed = false;
  state_.anchor_id = (vs.anchor_id > state_.anchor_id ? vs.anchor_id : state_.anchor_id) + 1;
  state_.ref = control::ReferenceState{};
  state_.ref.X_WSref = reference_pose_of(vs);
  decoupler_.reset_intent();
}

// --- Decoupling aids and coupling meter (decoupling.hpp, coupling_metrics.hpp) ---

math::Twist StationCore::decouple(const StationInput& in, const math::Twist& command, double dt) {
  if (!decoupler_.any_enabled()) return command;
  return decoupler_.step(command, in.X_MH, in.V_H, dt, state_.armed);
}

void StationCore::render_aid(StationOutput& out, bool input_ok) {
  out.decoupling = decoupler_.status();
  if (!decoupler_.any_enabled() || !input_ok) return;
  out.tau_fb_M = control::clamp_wrench(Wrench(out.tau_fb_M + out.decoupling.tau_aid_M),
                                       params_.feedback.force_limit_M,
                                       params_.feedback.torque_limit_M);
}

void StationCore::meter_coupling(const StationInput& in) {
  if (!state_.armed) {
    meter_.flush();
    return;
  }
  math::Vec6 u;
  u << state_.ref.v_ref_Sref, state_.ref.w_ref_Sref;
  meter_.update(in.t, u, in.intended_axis);
}

// --- end decoupling ---

double StationCore::watchdog_gain(double age) const {
  if (age <= params_.feedback_ramp_start) return 1.0;
  if (age >= params_.feedback_timeout) return 0.0;
  return (params_.feedback_timeout - age) /
         (params_.feedback_timeout - params_.feedback_ramp_start);
}

const char* to_string(StationStatus s) {
  switch (s) {
    case StationStatus::kOk: return "ok";
    case StationStatus::kWaitingForVehicleState: return "waiting_for_vehicle_state";
    case StationStatus::kFeedbackStale: return "feedback_stale";
    case StationStatus::kFeedbackLost: return "feedback_lost";
    case StationStatus::kVehicleHeld: return "vehicle_held";
    case StationStatus::kInvalidInput: return "invalid_input";
    case StationStatus::kWaitingForEcho: return "waiting_for_echo";
    case StationStatus::kWaitingForTrack: return "waiting_for_track";
  }
  return "unknown";
}

// Proof that the station -> vehicle direction works now: the newest Feedback is fresh and
// echoes one of our references, which the vehicle had received recently when it sent the
// echo. The echo's stamp is ours (station clock), so a reference of an earlier session (a
// restarted station) cannot count.
bool StationCore::vehicle_hears(const StationInput& in, double feedback_age) const {
  if (in.feedback == nullptr || in.feedback->echo_sequence == 0 || state_.first_stamp_ns < 0) return false;
  const msgs::Feedback& fb = *in.feedback;
  // A Feedback received after this cycle's clock was read has a small negative age: fresh.
  return feedback_age <= params_.feedback_timeout &&
         fb.echo_stamp_ns >= state_.first_stamp_ns && fb.echo_stamp_ns <= to_ns(in.t) &&
         fb.echo_held_ns >= 0 && 1e-9 * static_cast<double>(fb.echo_held_ns) <= params_.feedback_timeout;
}

// Latches an arm request, then arms once the vehicle hears us.
void StationCore::handle_command(const StationInput& in, StationOutput& out) {
  if (in.command == OperatorCommand::kDisarm) {
    state_.armed = false;
    state_.arm_pending = false;
  } else if (in.command == OperatorCommand::kArm && !state_.armed) {
    state_.arm_pending = true;
  }
  out.vehicle_hears = vehicle_hears(in, out.feedback_age);
  if (!state_.arm_pending) return;
  if (in.vehicle_state == nullptr) {
    out.status = StationStatus::kWaitingForVehicleState;
  } else if (!out.vehicle_hears) {
    out.status = StationStatus::kWaitingForEcho;
  } else {
    arm(*in.vehicle_state);
  }
}

// The arming ramp: 0 until the vehicle tracks our anchor and hears us, then up to 1 over
// arm_ramp_s. A single Feedback that fails the echo check (a lost or jittered sample) holds
// the gain where it is; no Feedback with a good echo received for longer than
// feedback_timeout (a link outage, a one-way link) puts it back to 0, and so does losing the
// track.
void StationCore::step_command_gain(const StationInput& in, double dt, bool heard) {
  if (heard) state_.last_heard_t = in.feedback_received_t;
  const double t = in.t;
  const bool lost = t - state_.last_heard_t > params_.feedback_timeout;
  if (!state_.armed || !state_.vehicle_confirmed || lost) {
    state_.command_gain = 0.0;
  } else if (!heard) {
    return;
  } else if (params_.arm_ramp_s <= 0.0) {
    state_.command_gain = 1.0;
  } else {
    state_.command_gain = std::min(1.0, state_.command_gain + dt / params_.arm_ramp_s);
  }
}

// Stage 1: the vehicle's view of the session. A VehicleState tracking our anchor confirms the
// arm; one holding after that disarms. Until the vehicle tracks our anchor, each new
// VehicleState puts the reference back on the pose the vehicle holds: what is integrated while
// nobody follows it would become a jump when the vehicle arms on it (after a long reference
// outage, or with a restarted vehicle).
void StationCore::follow_vehicle_state(const StationInput& in, StationOutput& out) {
  if (state_.armed && in.vehicle_state != nullptr) {
    const msgs::VehicleState& vs = *in.vehicle_state;
    if (vs.mode == msgs::Mode::kTrack && vs.anchor_id == state_.anchor_id) {
      state_.vehicle_confirmed = true;
    } else if (state_.vehicle_confirmed && vs.mode == msgs::Mode::kHold) {
      state_.armed = false;
      out.status = StationStatus::kVehicleHeld;
    }
  }
  if (state_.armed && !state_.vehicle_confirmed) out.status = StationStatus::kWaitingForTrack;

  if (in.vehicle_state != nullptr) {
    const msgs::VehicleState& vs = *in.vehicle_state;
    if (state_.armed && !state_.vehicle_confirmed && vs.anchor_id != state_.anchor_id &&
        vs.header.sequence_number != state_.last_state_sequence)
      state_.ref.X_WSref = reference_pose_of(vs);
    state_.last_state_sequence = vs.header.sequence_number;
  }
}

// Stage 2: round trip of the newest Feedback (its echo of our reference stamp, minus the time
// the vehicle held that reference) and the delay scale it gives the command.
double StationCore::measure_delay(const StationInput& in, StationOutput& out, bool input_ok,
                                  double dt) {
  const bool echoed = in.feedback != nullptr && in.feedback->echo_sequence != 0;
  out.round_trip = echoed ? in.feedback_received_t - 1e-9 * static_cast<double>(in.feedback->echo_stamp_ns +
                                                                                  in.feedback->echo_held_ns)
                          : -1.0;
  return delay_scale_step(params_.delay_scaling, out.delay, echoed, out.round_trip,
                          out.feedback_age, input_ok ? dt : 0.0);
}

// Stage 3: the reference. Integrate only while armed; hold mode freezes it (the vehicle
// ignores it).
void StationCore::integrate_reference(const StationInput& in, StationOutput& out, bool input_ok,
                                      double dt, double scale) {
  if (input_ok && dt > 0.0) step_command_gain(in, dt, out.vehicle_hears);
  if (!input_ok) state_.command_gain = 0.0;
  out.command_gain = state_.command_gain;
  if (input_ok && dt > 0.0) {
    const Twist command = state_.command_gain * scale *
                          decouple(in, control::rate_control_command(params_.rate, in.X_MH), dt);
    if (state_.armed) state_.ref = control::step_reference(params_.rate, state_.ref, command, dt);
  }
  if (!state_.armed) {
    state_.ref.v_ref_Sref.setZero();
    state_.ref.w_ref_Sref.setZero();
  }
  if (input_ok) {
    state_.last_t = in.t;
    state_.has_last_t = true;
  }
}

// Stage 4: the Reference sample to publish.
void StationCore::write_reference(const StationInput& in, StationOutput& out) {
  msgs::Reference& r = out.reference;
  r.header.vehicle_id = params_.vehicle_id;
  r.header.sequence_number = ++state_.sequence;
  r.header.stamp_ns = to_ns(in.t);
  if (state_.first_stamp_ns < 0) state_.first_stamp_ns = r.header.stamp_ns;
  for (int i = 0; i < 3; ++i) {
    r.p_WSref[i] = state_.ref.X_WSref.p[i];
    r.v_ref_Sref[i] = state_.ref.v_ref_Sref[i];
    r.w_ref_Sref[i] = state_.ref.w_ref_Sref[i];
  }
  math::quat_to_wxyz(math::Quat(state_.ref.X_WSref.R).normalized(), r.q_WSref);
  r.mode = state_.armed ? msgs::Mode::kTrack : msgs::Mode::kHold;
  r.anchor_id = state_.anchor_id;
  out.mode = r.mode;
}

// Stage 5: the feedback wrench of eq. (12) with its watchdog gain, the passivity hook, and the
// status the feedback gives.
void StationCore::render_feedback(const StationInput& in, StationOutput& out, bool input_ok,
                                  double dt) {
  Wrench wrench_ext = Wrench::Zero();
  out.feedback_gain = 0.0;
  if (in.feedback != nullptr) {
    out.feedback_gain = watchdog_gain(out.feedback_age);
    for (int i = 0; i < 6; ++i) wrench_ext[i] = in.feedback->wrench_ext_S[i];
  }
  if (!wrench_ext.allFinite()) {
    wrench_ext.setZero();
    out.feedback_gain = 0.0;
  }
  if (out.status == StationStatus::kOk) {
    if (out.feedback_gain <= 0.0) {
      out.status = StationStatus::kFeedbackLost;
    } else if (out.feedback_gain < 1.0) {
      out.status = StationStatus::kFeedbackStale;
    }
  }
  if (input_ok) {
    out.fb = control::feedback_wrench(params_.feedback, in.X_MH, wrench_ext, out.feedback_gain);
    if (params_.passivity.mode != passivity::Mode::kOff) apply_passivity(in, out, dt);
    out.passivity_energy_J = out.passivity_port.energy_in_J;
    out.reference.passivity_energy_J = out.passivity_energy_J;
  } else {
    out.fb = control::FeedbackWrenches{};
    out.status = StationStatus::kInvalidInput;
  }
}

// Passivity hook (optional, default off). The PC damps the interaction part against the
// commanded rate when the energy the vehicle reported (Feedback::passivity_energy_J) does not
// cover what the link would give the operator. Our own goes out in
// Reference::passivity_energy_J.
void StationCore::apply_passivity(const StationInput& in, StationOutput& out, double dt) {
  const double remote_in_J = in.feedback != nullptr ? in.feedback->passivity_energy_J : 0.0;
  Twist xi_cmd_Sref;
  xi_cmd_Sref << state_.ref.v_ref_Sref, state_.ref.w_ref_Sref;
  const Wrench F_M = passivity::force_port_step(params_.passivity, out.passivity_port,
                                                out.fb.interaction_M, xi_cmd_Sref,
                                                remote_in_J, dt,
                                                &out.passivity);
  if (out.passivity.damping > 0.0) {
    out.fb.interaction_M = F_M;
    out.fb.total_M = control::clamp_wrench(Wrench(out.fb.recentering_M + F_M),
                                           params_.feedback.force_limit_M,
                                           params_.feedback.torque_limit_M);
  }
}

const StationOutput& StationCore::step(const StationInput& in) {
  StationOutput& out = state_.out;
  out.status = StationStatus::kOk;
  const double dt = state_.has_last_t ? in.t - state_.last_t : 0.0;
  const bool input_ok = std::isfinite(in.t) && finite_pose(in.X_MH) &&
                        (!state_.has_last_t || dt > 0.0);
  out.feedback_age = in.feedback != nullptr ? in.t - in.feedback_received_t : -1.0;

  handle_command(in, out);
  if (in.set_axis_lock) decoupler_.set_lock(in.axis_lock);
  follow_vehicle_state(in, out);
  const double scale = measure_delay(in, out, input_ok, dt);
  integrate_reference(in, out, input_ok, dt, scale);
  write_reference(in, out);
  meter_coupling(in);
  render_feedback(in, out, input_ok, dt);
  // Armed, but the vehicle's echo is not fresh: the command is held at zero (say why).
  if (state_.armed && !out.vehicle_hears &&
      (out.status == StationStatus::kOk || out.status == StationStatus::kFeedbackStale))
    out.status = StationStatus::kWaitingForEcho;
  out.tau_fb_M = out.fb.total_M;
  render_aid(out, input_ok);
  return out;
}

}  // namespace teleop::station
