#include "station_config.hpp"

#include "config_helpers.hpp"

namespace teleop::service {

StationConfig load_station_config(const CommandLine& cli) {
  const config::Map root = config::Map::load_file(cli.config_path);
  StationConfig c;
  c.common = load_common(root, "station", cli);
  const config::Map dds = root.child("dds");
  c.reference_qos = load_stream_qos(dds, "reference", c.reference_qos);
  c.feedback_qos = load_stream_qos(dds, "feedback", c.feedback_qos);
  c.state_qos = load_stream_qos(dds, "state", c.state_qos);
  c.core.vehicle_id = c.common.run.vehicle_id;
  c.core.passivity = load_passivity(root.child("station"), c.core.passivity);

  if (const auto rc = root.optional_child("rate_control")) {
    auto& r = c.core.rate;
    r.v_max = config::positive(*rc, "v_max", rc->get<double>("v_max", r.v_max));
    r.w_max = config::positive(*rc, "w_max", rc->get<double>("w_max", r.w_max));
    r.v_ref_limit_S = get_positive_vec<3>(*rc, "v_ref_limit", r.v_ref_limit_S);
    r.w_ref_limit_S = get_positive_vec<3>(*rc, "w_ref_limit", r.w_ref_limit_S);
    r.a_ref_limit_S = get_vec<3>(*rc, "a_ref_limit", r.a_ref_limit_S);
    r.alpha_ref_limit_S = get_vec<3>(*rc, "alpha_ref_limit", r.alpha_ref_limit_S);
  }
  if (const auto fb = root.optional_child("feedback")) {
    auto& f = c.core.feedback;
    f.K_rec = get_vec<6>(*fb, "K_rec", f.K_rec);
    for (int i = 0; i < 6; ++i) fb->check("K_rec", f.K_rec[i] >= 0, f.K_rec[i], "must be >= 0");
    f.r_ST_S = get_vec<3>(*fb, "r_ST", f.r_ST_S);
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
  if (const auto h = root.optional_child("haptic")) {
    config::one_of(*h, "backend", h->get<std::string>("backend", "simulated"), {"simulated"});
    if (const auto adm = h->optional_child("admittance")) {
      c.haptic.admittance.M_adm = get_positive_vec<6>(*adm, "M", c.haptic.admittance.M_adm);
      c.haptic.admittance.D_adm = get_positive_vec<6>(*adm, "D", c.haptic.admittance.D_adm);
    }
    if (const auto op = h->optional_child("operator")) {
      const auto model = config::one_of(*op, "model", op->get<std::string>("model", "paper_like"),
                                        {"paper_like", "perfect"});
      c.haptic.human = model == "perfect" ? sim::perfect_operator() : sim::paper_like_operator();
      c.haptic.human.seed = op->get<std::uint64_t>("seed", c.haptic.human.seed);
    }
    c.haptic.auto_arm = h->get<bool>("auto_arm", c.haptic.auto_arm);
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
  c.writer_handover_ns = load_writer_handover(val, c.core.feedback_timeout, "feedback.timeout_s");
  if (const auto& v = val) {
    if (const auto f = v->optional_child("feedback")) {
      auto& l = c.feedback_limits;
      l.force_abs_max_N = config::positive(*f, "force_abs_max_N", f->get<double>("force_abs_max_N", l.force_abs_max_N));
      l.torque_abs_max_Nm =
          config::positive(*f, "torque_abs_max_Nm", f->get<double>("torque_abs_max_Nm", l.torque_abs_max_Nm));
    }
    if (const auto s = v->optional_child("state")) {
      auto& l = c.state_limits;
      l.position_abs_max_m =
          config::positive(*s, "position_abs_max_m", s->get<double>("position_abs_max_m", l.position_abs_max_m));
      l.linear_speed_max_mps =
          config::positive(*s, "linear_speed_max_mps", s->get<double>("linear_speed_max_mps", l.linear_speed_max_mps));
      l.angular_speed_max_radps = config::positive(
          *s, "angular_speed_max_radps", s->get<double>("angular_speed_max_radps", l.angular_speed_max_radps));
    }
  }
  c.link = load_link(root, {"reference"});
  root.finish();
  if (c.common.run.scenario.empty())
    throw config::ConfigError(root.display_name() + ": no scenario given ('station.scenario' or --scenario)");
  try {
    c.scenario = sim::load_scenario(c.common.run.scenario);
  } catch (const std::exception& e) {
    throw config::ConfigError(e.what());
  }
  return c;
}

}  // namespace teleop::service
