#pragma once
// The station's own parameter lists (config/fields.hpp); the shared sections are in
// common_fields.hpp. Each key is written here once.

#include "common_fields.hpp"
#include "station/station_core.hpp"
#include "station_config.hpp"

namespace teleop::service {

// `rate_control`: eq. (8)-(9) and the arming ramp.
template <class V>
void rate_control_fields(V& v, station::StationParams& p) {
  control::RateControlParams& r = p.rate;
  v("v_max", r.v_max, "1/s", rule::positive(), "eq. (8) gain: handle offset [m] -> velocity [m/s]");
  v("w_max", r.w_max, "1/s", rule::non_negative(), "eq. (9) gain: handle skew part -> angular rate [rad/s]");
  v("v_ref_limit", r.v_ref_limit_Sref, "m/s", rule::positive(), "|v_ref| per axis of Sref");
  v("w_ref_limit", r.w_ref_limit_Sref, "rad/s", rule::positive(), "|w_ref| per axis of Sref");
  v("a_ref_limit", r.a_ref_limit_Sref, "m/s^2", rule::any(), "reference velocity slew per axis");
  v("alpha_ref_limit", r.alpha_ref_limit_Sref, "rad/s^2", rule::any(), "reference angular rate slew per axis");
  v("arm_ramp_s", p.arm_ramp_s, "s", rule::non_negative(), "after arming, the command rises from zero over this time");
  v.section("delay_scaling", "slow the command at a long round trip (docs/control.md)", [&](auto& d) {
    station::DelayScalingParams& s = p.delay_scaling;
    d("enabled", s.enabled, "", rule::any(), "scale the command by the measured round trip");
    d("reference_rtt_s", s.reference_rtt_s, "s", rule::positive(), "round trip up to which the command is not scaled");
    d("min_scale", s.min_scale, "-",
      rule::positive() & rule::at_most(1.0, "(a scale above 1 would speed up a delayed loop)"), "floor of the scale");
    d("decay_s", s.decay_s, "s", rule::positive(), "time constant of the estimate's fall");
    d("max_rtt_s", s.max_rtt_s, "s", rule::above(s.reference_rtt_s), "a longer measured round trip is an outlier");
  });
}

// `feedback`: eq. (10)-(12), the force the operator feels, and its watchdog.
template <class V>
void feedback_fields(V& v, station::StationParams& p) {
  auto& f = p.feedback;
  v("K_rec", f.K_rec, "N/m; N m/rad", rule::non_negative(), "recentering stiffness per axis of M");
  v("force_limit", f.force_limit_M, "N", rule::positive(), "feedback force saturation per axis of M");
  v("torque_limit", f.torque_limit_M, "N m", rule::positive(), "feedback torque saturation per axis of M");
  v("recentering", f.recentering_enabled, "", rule::any(), "render the recentering spring");
  v("interaction", f.interaction_enabled, "", rule::any(), "render the contact wrench");
  v("ramp_start_s", p.feedback_ramp_start, "s", rule::non_negative(), "feedback age at which the interaction part starts fading");
  v("timeout_s", p.feedback_timeout, "s", rule::positive() & rule::above(p.feedback_ramp_start),
    "feedback age at which it is zero (the station's watchdog)");
}

// `decoupling`: the decoupling aids (station/decoupling.hpp; default all off).
template <class V>
void decoupling_fields(V& v, station::DecouplingParams& p) {
  using station::AxisLock;
  v.section("adaptive", "stiffen the axes the operator does not command", [&](auto& a) {
    a("enabled", p.adaptive.enabled, "", rule::any(), "on");
    a("K_extra", p.adaptive.K_extra, "N/m; N m/rad", rule::any(), "extra stiffness per axis, fully stiffened");
    a("D_extra", p.adaptive.D_extra, "N s/m; N m s/rad", rule::any(), "extra damping per axis, fully stiffened");
  });
  v.section("snap", "snap off the axes the operator does not command", [&](auto& s) {
    s("enabled", p.snap.enabled, "", rule::any(), "on");
    s("enter_ratio", p.snap.enter_ratio, "-", rule::in(0.0, 1.0), "an axis is snapped off below this ratio");
    s("exit_ratio", p.snap.exit_ratio, "-", rule::in(0.0, 1.0) & rule::above(p.snap.enter_ratio),
      "and released above this one");
  });
  v.section("lock", "axis locks the operator may command", [&](auto& l) {
    l("enabled", p.lock.enabled, "", rule::any(), "accept the operator's lock commands");
    l.choice("initial", p.lock.initial,
             {{"free", AxisLock::kFree}, {"translation_only", AxisLock::kTranslationOnly},
              {"rotation_only", AxisLock::kRotationOnly}, {"x", AxisLock::kX}, {"y", AxisLock::kY},
              {"z", AxisLock::kZ}, {"roll", AxisLock::kRoll}, {"pitch", AxisLock::kPitch}, {"yaw", AxisLock::kYaw}},
             "lock in force at start");
  });
}

// `validation.feedback`: the wrench limits of received feedback.
template <class V>
void fields(V& v, safety::FeedbackLimits& l) {
  v("force_abs_max_N", l.force_abs_max_N, "N", rule::positive(), "largest |force| per axis accepted");
  v("torque_abs_max_Nm", l.torque_abs_max_Nm, "N m", rule::positive(), "largest |torque| per axis accepted");
}

// Every station key but `dds` and `haptic` (the device registry's).
template <class V>
void fields(V& v, StationConfig& c) {
  common_fields(v, c.common, "station", [&](auto& s) { passivity_section(s, c.core.passivity); });
  v.section("rate_control", "eq. (8)-(9), paper Table I", [&](auto& s) { rate_control_fields(s, c.core); });
  v.section("feedback", "eq. (10)-(12)", [&](auto& s) { feedback_fields(s, c.core); });
  v.section("decoupling", "decoupling aids (default all off: the paper's method)",
            [&](auto& s) { decoupling_fields(s, c.core.decoupling); });
  v.checked_section("validation", "received samples outside these are rejected and counted", [&](auto& s) {
    handover_fields(s, c.receive_timing, c.core.feedback_timeout);
    s.section("feedback", "wrench limits of received feedback", [&](auto& f) { fields(f, c.feedback_limits); });
    s.section("state", "motion limits of received vehicle state", [&](auto& f) { motion_limit_fields(f, c.state_limits); });
  });
  link_section(v, c.link, {stream_name<msgs::Reference>()});
}

}  // namespace teleop::service
