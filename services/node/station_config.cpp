#include "station_config.hpp"

#include "config_helpers.hpp"

namespace teleop::service {

namespace {

void load_rate_control(const config::Map& rc, control::RateControlParams& r) {
  r.v_max = config::positive(rc, "v_max", rc.get<double>("v_max", r.v_max));
  r.w_max = config::non_negative(rc, "w_max", rc.get<double>("w_max", r.w_max));
  r.v_ref_limit_S = get_positive_vec<3>(rc, "v_ref_limit", r.v_ref_limit_S);
  r.w_ref_limit_S = get_positive_vec<3>(rc, "w_ref_limit", r.w_ref_limit_S);
  r.a_ref_limit_S = get_vec<3>(rc, "a_ref_limit", r.a_ref_limit_S);
  r.alpha_ref_limit_S = get_vec<3>(rc, "alpha_ref_limit", r.alpha_ref_limit_S);
}

void load_delay_scaling(const config::Map& d, station::DelayScalingParams& p) {
  p.enabled = d.get<bool>("enabled", p.enabled);
  p.reference_rtt_s = config::positive(d, "reference_rtt_s", d.get<double>("reference_rtt_s", p.reference_rtt_s));
  p.min_scale = config::positive(d, "min_scale", d.get<double>("min_scale", p.min_scale));
  d.check("min_scale", p.min_scale <= 1.0, p.min_scale, "must be <= 1 (a scale above 1 would speed up a delayed loop)");
  p.decay_s = config::positive(d, "decay_s", d.get<double>("decay_s", p.decay_s));
  p.max_rtt_s = d.get<double>("max_rtt_s", p.max_rtt_s);
  d.check("max_rtt_s", p.max_rtt_s > p.reference_rtt_s, p.max_rtt_s,
          "must be > rate_control.delay_scaling.reference_rtt_s");
}

}  // namespace

StationSetup load_station(const config::Map& root, const CommandLine& cli) {
  StationSetup setup;
  StationConfig& c = setup.config;
  c.common = load_common(root, "station", cli);
  c.core.vehicle_id = c.common.run.vehicle_id;
  c.core.passivity = load_passivity(root.child("station"), c.core.passivity);

  if (const auto rc = root.optional_child("rate_control")) {
    load_rate_control(*rc, c.core.rate);
    c.core.arm_ramp_s = config::non_negative(*rc, "arm_ramp_s", rc->get<double>("arm_ramp_s", c.core.arm_ramp_s));
    if (const auto d = rc->optional_child("delay_scaling")) load_delay_scaling(*d, c.core.delay_scaling);
  }
  if (const auto fb = root.optional_child("feedback")) {
    auto& f = c.core.feedback;
    f.K_rec = get_vec<6>(*fb, "K_rec", f.K_rec);
    for (int i = 0; i < 6; ++i) fb->check("K_rec", f.K_rec[i] >= 0, f.K_rec[i], "must be >= 0");
    f.force_limit_M = get_positive_vec<3>(*fb, "force_limit", f.force_limit_M);
    f.torque_limit_M = get_positive_vec<3>(*fb, "torque_limit", f.torque_limit_M);
    f.recentering_enabled = fb->get<bool>("recentering", f.recentering_enabled);
    f.interaction_enabled = fb->get<bool>("interaction", f.interaction_enabled);
    c.core.feedback_ramp_start =
        config::non_negative(*fb, "ramp_start_s", fb->get<double>("ramp_start_s", c.core.feedback_ramp_start));
    c.core.feedback_timeout =
        config::positive(*fb, "timeout_s", fb->get<double>("timeout_s", c.core.feedback_timeout));
    fb->check("timeout_s", c.core.feedback_timeout > c.core.feedback_ramp_start, c.core.feedback_timeout,
              "must be > feedback.ramp_start_s");
  }
  if (const auto d = root.optional_child("decoupling")) {
    auto& p = c.core.decoupling;
    if (const auto a = d->optional_child("adaptive")) {
      p.adaptive.enabled = a->get<bool>("enabled", p.adaptive.enabled);
      p.adaptive.K_extra = get_vec<6>(*a, "K_extra", p.adaptive.K_extra);
      p.adaptive.D_extra = get_vec<6>(*a, "D_extra", p.adaptive.D_extra);
    }
    if (const auto s = d->optional_child("snap")) {
      p.snap.enabled = s->get<bool>("enabled", p.snap.enabled);
      p.snap.enter_ratio = config::in_range(*s, "enter_ratio", s->get<double>("enter_ratio", p.snap.enter_ratio), 0.0, 1.0);
      p.snap.exit_ratio = config::in_range(*s, "exit_ratio", s->get<double>("exit_ratio", p.snap.exit_ratio), 0.0, 1.0);
      s->check("exit_ratio", p.snap.exit_ratio > p.snap.enter_ratio, p.snap.exit_ratio,
               "must be > decoupling.snap.enter_ratio");
    }
    if (const auto l = d->optional_child("lock")) {
      p.lock.enabled = l->get<bool>("enabled", p.lock.enabled);
      const auto initial = config::one_of(*l, "initial", l->get<std::string>("initial", "free"),
                                          {"free", "translation_only", "rotation_only", "x", "y", "z",
                                           "roll", "pitch", "yaw"});
      station::axis_lock_from_string(initial.c_str(), &p.lock.initial);  // one_of checked the name
    }
  }
  const auto val = root.optional_child("validation");
  c.receive_timing = load_receive_timing(val, c.core.feedback_timeout, "feedback.timeout_s");
  if (const auto& v = val) {
    if (const auto f = v->optional_child("feedback")) {
      auto& l = c.feedback_limits;
      l.force_abs_max_N = config::positive(*f, "force_abs_max_N", f->get<double>("force_abs_max_N", l.force_abs_max_N));
      l.torque_abs_max_Nm =
          config::positive(*f, "torque_abs_max_Nm", f->get<double>("torque_abs_max_Nm", l.torque_abs_max_Nm));
    }
    if (const auto s = v->optional_child("state")) load_motion_limits(*s, c.state_limits);
  }
  c.link = load_link(root, {"reference"});
  devices::BackendContext ctx;
  ctx.rate_hz = c.common.realtime.rate_hz;
  ctx.scenario = cli.scenario;
  setup.device = devices::make_haptic(root.child("haptic"), ctx);
  root.finish();
  return setup;
}

}  // namespace teleop::service
