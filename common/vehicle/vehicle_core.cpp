#include "vehicle/vehicle_core.hpp"

#include <cmath>

namespace teleop::vehicle {
namespace {

std::int64_t to_ns(double t) { return static_cast<std::int64_t>(std::llround(t * 1e9)); }

bool finite_state(const MeasuredState& s) {
  return s.X_WS.R.allFinite() && s.X_WS.p.allFinite() && s.v_W.allFinite() && s.w_S.allFinite();
}

}  // namespace

VehicleCore::VehicleCore(const VehicleParams& params) : params_(params) {}

void VehicleCore::enter_hold(const SE3& X_WS) {
  state_.mode = msgs::Mode::kHold;
  state_.X_WS_hold = X_WS;
  state_.hold_pose_valid = true;
  state_.out.passivity_drift.drift_S.setZero();  // a re-arm re-anchors: no drift to return
}

// Stage 1: mode transitions from the platform's health, the reference and the watchdog.
// Returns the reference this step may use (none while the platform is faulty).
const msgs::Reference* VehicleCore::update_mode(const VehicleInput& in, const SE3& X_WS,
                                                double* ref_age_out) {
  VehicleOutput& out = state_.out;
  const msgs::Reference* ref = in.platform_ok ? in.reference : nullptr;
  if (!in.platform_ok) {
    if (state_.mode == msgs::Mode::kTrack) enter_hold(X_WS);
    out.status = VehicleStatus::kPlatformFault;
  }
  const double ref_age = ref != nullptr ? in.t - in.reference_received_t : 0.0;
  *ref_age_out = ref_age;
  if (state_.mode == msgs::Mode::kTrack) {
    if (ref == nullptr || ref_age > params_.reference_timeout) {
      ++state_.reference_timeouts;
      enter_hold(X_WS);
      out.status = VehicleStatus::kReferenceTimeout;
    } else if (ref->mode == msgs::Mode::kHold) {
      enter_hold(X_WS);
    } else if (ref->anchor_id != state_.anchor_id) {
      state_.anchor_id = ref->anchor_id;  // re-armed while tracking: follow the new anchor
    }
  } else if (ref != nullptr && ref->mode == msgs::Mode::kTrack &&
             ref_age <= params_.reference_timeout) {
    try_arm(*ref);
  }
  return ref;
}

// An arming reference while holding: a new anchor near the hold pose starts tracking.
void VehicleCore::try_arm(const msgs::Reference& ref) {
  VehicleOutput& out = state_.out;
  const math::Vec3 p_ref(ref.p_WSref[0], ref.p_WSref[1], ref.p_WSref[2]);
  const math::Mat3 R_ref = math::quat_from_wxyz(ref.q_WSref).normalized().toRotationMatrix();
  const bool near_hold =
      (p_ref - state_.X_WS_hold.p).norm() <= params_.arm_max_offset_m &&
      math::log_so3<double>(state_.X_WS_hold.R.transpose() * R_ref).norm() <= params_.arm_max_offset_rad;
  if (ref.anchor_id != state_.anchor_id && ref.anchor_id != 0 && !near_hold) {
    out.status = VehicleStatus::kAnchorTooFar;
  } else if (ref.anchor_id != state_.anchor_id && ref.anchor_id != 0) {
    state_.mode = msgs::Mode::kTrack;
    state_.anchor_id = ref.anchor_id;
  } else {
    out.status = VehicleStatus::kStaleAnchorIgnored;
  }
}

// Stage 2: the reference for this step (out.X_WSref, v_ref_W, w_ref_Sref): the received one,
// extrapolated over its age and shaped by the passivity hook while tracking; the hold pose
// otherwise.
void VehicleCore::set_reference(const VehicleInput& in, const msgs::Reference* ref,
                                double ref_age, const Wrench& wrench_ext) {
  VehicleOutput& out = state_.out;
  if (state_.mode != msgs::Mode::kTrack) {
    out.X_WSref = state_.X_WS_hold;
    out.v_ref_W.setZero();
    out.w_ref_Sref.setZero();
    return;
  }
  SE3 X_ref;
  X_ref.p = Vec3(ref->p_WSref[0], ref->p_WSref[1], ref->p_WSref[2]);
  X_ref.R = math::quat_from_wxyz(ref->q_WSref).normalized().toRotationMatrix();
  Vec3 v_ref_Sref(ref->v_ref_Sref[0], ref->v_ref_Sref[1], ref->v_ref_Sref[2]);
  Vec3 w_ref_Sref(ref->w_ref_Sref[0], ref->w_ref_Sref[1], ref->w_ref_Sref[2]);
  if (params_.extrapolate_reference && ref_age > 0.0) {
    math::Twist xi;
    xi << v_ref_Sref, w_ref_Sref;
    X_ref = math::integrate_body(X_ref, xi, ref_age);
  }
  if (params_.passivity.mode != passivity::Mode::kOff) {
    apply_passivity(in, *ref, wrench_ext, &X_ref, &v_ref_Sref, &w_ref_Sref);
  }
  out.X_WSref = X_ref;
  out.v_ref_W = X_ref.R * v_ref_Sref;
  out.w_ref_Sref = w_ref_Sref;
}

// Passivity hook (optional, default off). The PC may slow the reference along the contact
// wrench; what it holds back is drift, applied to the pose as X_ref exp(drift) and returned
// when the energy budget allows. The station's energy comes in Reference::passivity_energy_J,
// ours goes out in Feedback::passivity_energy_J.
void VehicleCore::apply_passivity(const VehicleInput& in, const msgs::Reference& ref,
                                  const Wrench& wrench_ext, SE3* X_ref, Vec3* v_ref_Sref,
                                  Vec3* w_ref_Sref) {
  VehicleOutput& out = state_.out;
  const double dt = state_.has_last_t ? in.t - state_.last_t : 0.0;
  math::Twist xi;
  xi << *v_ref_Sref, *w_ref_Sref;
  xi = passivity::flow_port_step_with_drift(params_.passivity, out.passivity_port,
                                            out.passivity_drift, xi, wrench_ext,
                                            ref.passivity_energy_J, dt, &out.passivity);
  *X_ref = math::integrate_body(*X_ref, out.passivity_drift.drift_S, 1.0);
  *v_ref_Sref = xi.head<3>();
  *w_ref_Sref = xi.tail<3>();
}

// Stage 3: the impedance law of eq. (4)-(7) on the tracking error, and the step's status.
void VehicleCore::run_impedance(const VehicleInput& in, const MeasuredState& x,
                                const Wrench& wrench_ext, bool measurement_ok) {
  VehicleOutput& out = state_.out;
  out.error = control::tracking_error<double>(x.X_WS.R, x.X_WS.p, x.v_W, x.w_S, out.X_WSref.R,
                                              out.X_WSref.p, out.v_ref_W, out.w_ref_Sref);
  const control::ImpedanceOutput u =
      control::impedance_control(params_.impedance, out.error, x.X_WS.R, x.w_S, wrench_ext);
  out.u_S = u.u_S;
  if (u.saturated && out.status == VehicleStatus::kOk) out.status = VehicleStatus::kSaturated;
  if (!measurement_ok && in.platform_ok) out.status = VehicleStatus::kInvalidInput;
  out.mode = state_.mode;
  if (std::isfinite(in.t)) {  // passivity: the port's dt
    state_.last_t = in.t;
    state_.has_last_t = true;
  }
  out.passivity_energy_J = out.passivity_port.energy_in_J;
}

// Stage 4a: the Feedback sample (contact wrench, passivity energy, echo of the reference).
void VehicleCore::write_feedback(const VehicleInput& in, const msgs::Reference* ref,
                                 const Wrench& wrench_ext, std::int64_t stamp) {
  msgs::Feedback& fb = state_.out.feedback;
  fb.header.vehicle_id = params_.vehicle_id;
  fb.header.sequence_number = ++state_.feedback_sequence;
  fb.header.stamp_ns = stamp;
  for (int i = 0; i < 6; ++i) fb.wrench_ext_S[i] = wrench_ext[i];
  fb.in_contact = in.in_contact;
  fb.passivity_energy_J = state_.out.passivity_energy_J;
  if (ref != nullptr) {
    fb.echo_sequence = ref->header.sequence_number;
    fb.echo_stamp_ns = ref->header.stamp_ns;
    fb.echo_held_ns = stamp - to_ns(in.reference_received_t);
  } else {
    fb.echo_sequence = 0;
    fb.echo_stamp_ns = 0;
    fb.echo_held_ns = 0;
  }
}

// Stage 4b: the VehicleState sample (measured and reference pose, counters).
void VehicleCore::write_vehicle_state(const MeasuredState& x, const Wrench& wrench_ext, const Vec3& r_ST_S,
                                      std::int64_t stamp) {
  const VehicleOutput& out = state_.out;
  msgs::VehicleState& vs = state_.out.vehicle_state;
  vs.header.vehicle_id = params_.vehicle_id;
  vs.header.sequence_number = ++state_.state_sequence;
  vs.header.stamp_ns = stamp;
  for (int i = 0; i < 3; ++i) {
    vs.p_WS[i] = x.X_WS.p[i];
    vs.v_W[i] = x.v_W[i];
    vs.w_S[i] = x.w_S[i];
  }
  math::quat_to_wxyz(math::Quat(x.X_WS.R).normalized(), vs.q_WS);
  for (int i = 0; i < 3; ++i) vs.p_WSref[i] = out.X_WSref.p[i];
  math::quat_to_wxyz(math::Quat(out.X_WSref.R).normalized(), vs.q_WSref);
  for (int i = 0; i < 6; ++i) vs.wrench_ext_S[i] = wrench_ext[i];
  for (int i = 0; i < 3; ++i) vs.r_ST_S[i] = r_ST_S[i];
  vs.mode = state_.mode;
  vs.anchor_id = state_.anchor_id;
  vs.references_valid = state_.references_valid;
  vs.references_rejected = state_.references_rejected;
  vs.reference_timeouts = state_.reference_timeouts;
  vs.deadline_missed = state_.deadline_missed;
}

const VehicleOutput& VehicleCore::step(const VehicleInput& in) {
  VehicleOutput& out = state_.out;
  out.status = VehicleStatus::kOk;

  const bool measurement_ok = in.platform_ok && finite_state(in.state) && std::isfinite(in.t);
  if (measurement_ok) state_.last_good = in.state;
  const MeasuredState& x = state_.last_good;
  Wrench wrench_ext = in.wrench_ext_S;
  if (!wrench_ext.allFinite()) wrench_ext.setZero();
  if (!state_.hold_pose_valid) enter_hold(x.X_WS);

  double ref_age = 0.0;
  const msgs::Reference* ref = update_mode(in, x.X_WS, &ref_age);
  set_reference(in, ref, ref_age, wrench_ext);
  run_impedance(in, x, wrench_ext, measurement_ok);
  const std::int64_t stamp = to_ns(in.t);
  write_feedback(in, ref, wrench_ext, stamp);
  write_vehicle_state(x, wrench_ext, in.r_ST_S, stamp);
  return out;
}

}  // namespace teleop::vehicle
