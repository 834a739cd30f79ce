#include "runtime/lockstep_runner.hpp"

#include <cmath>
#include <fstream>
#include <ostream>
#include <stdexcept>
#include <utility>

namespace teleop::runtime {
namespace {

std::int64_t steps_of(double seconds, double dt) {
  return static_cast<std::int64_t>(std::llround(seconds / dt));
}

sim::OmavState initial_state(const sim::Scenario& s) {
  return s.initial_vehicle ? *s.initial_vehicle : sim::OmavState{};
}

template <std::size_t N, class V>
void copy_to(const V& v, std::array<double, N>& out) {
  for (std::size_t i = 0; i < N; ++i) out[i] = v[static_cast<Eigen::Index>(i)];
}

}  // namespace

LockstepConfig LockstepRunner::aligned(LockstepConfig c) {
  if (!(c.dt > 0.0)) throw std::invalid_argument("lockstep: 'dt' = " + std::to_string(c.dt) + " must be > 0");
  // The services' own rule set, under the keys a service config would use.
  link::validate(c.link.reference, "lockstep.link.reference");
  link::validate(c.link.feedback, "lockstep.link.feedback");
  link::validate(c.link.vehicle_state, "lockstep.link.vehicle_state");
  passivity::validate(c.station.passivity, "lockstep.station.passivity");
  passivity::validate(c.vehicle.passivity, "lockstep.vehicle.passivity");
  if (c.vehicle_state_every < 1) {
    throw std::invalid_argument("lockstep: 'vehicle_state_every' = " +
                                std::to_string(c.vehicle_state_every) + " must be >= 1");
  }
  control::ImpedanceParams& imp = c.vehicle.impedance;
  imp.mass = c.omav.mass_kg;
  imp.J = c.omav.inertia_diag_kgm2.asDiagonal();
  imp.g_W.setZero();  // the sim plant assumes gravity compensated below the control wrench
  imp.force_limit_S = c.omav.wrench_max.head<3>();
  imp.torque_limit_S = c.omav.wrench_max.tail<3>();
  c.omav.M_v = imp.M_v;
  c.omav.D_v = imp.D_v;
  c.omav.K_v = imp.K_v;
  c.human.seed = c.seed;
  c.ft.seed = c.seed * 0x9E3779B97F4A7C15ULL + 0x2545F4914F6CDD1DULL;  // a distinct stream
  return c;
}

LockstepRunner::LockstepRunner(const LockstepConfig& config, sim::Scenario scenario)
    : config_(aligned(config)),
      scenario_(std::move(scenario)),
      station_(config_.station),
      vehicle_(config_.vehicle),
      operator_(config_.human, scenario_),
      arm_(config_.admittance, config_.human),
      omav_(config_.omav, initial_state(scenario_)),
      ft_(config_.ft, scenario_.tool),
      to_vehicle_(config_.link.reference, 0),
      feedback_to_station_(config_.link.feedback, 0),
      state_to_station_(config_.link.vehicle_state, 0),
      dt_ns_(std::llround(config_.dt * 1e9)) {
  config_.station.feedback.r_ST_S = scenario_.tool.r_ST_S;
  const double duration = config_.duration_s > 0.0 ? config_.duration_s
                                                   : sim::total_duration_s(scenario_);
  total_steps_ = steps_of(duration, config_.dt);
  if (config_.record_trace) trace_.reserve(static_cast<std::size_t>(total_steps_ + 1));
}

void LockstepRunner::step() {
  const double dt = config_.dt;
  const double t = static_cast<double>(k_) * dt;

  const link::TimeNs t_ns = k_ * dt_ns_;

  // 1. Link deliveries (receipt time = now on the receiver's clock; both clocks are virtual).
  while (to_vehicle_.pop_due(t_ns, popped_reference_)) {
    if (has_reference_ && popped_reference_.header.sequence_number <=
                              last_reference_.header.sequence_number) {
      ++reference_receipt_.rejected_stale;
      vehicle_.note_reference_rejected();
      continue;
    }
    last_reference_ = popped_reference_;
    has_reference_ = true;
    reference_received_t_ = t;
    ++reference_receipt_.accepted;
    vehicle_.note_reference_valid();
  }
  while (feedback_to_station_.pop_due(t_ns, popped_feedback_)) {
    if (has_feedback_ && popped_feedback_.header.sequence_number <=
                             last_feedback_.header.sequence_number) {
      ++feedback_receipt_.rejected_stale;
      continue;
    }
    last_feedback_ = popped_feedback_;
    has_feedback_ = true;
    feedback_received_t_ = t;
    ++feedback_receipt_.accepted;
  }
  while (state_to_station_.pop_due(t_ns, popped_state_)) {
    if (has_state_ && popped_state_.header.sequence_number <= last_state_.header.sequence_number) {
      ++state_receipt_.rejected_stale;
      continue;
    }
    last_state_ = popped_state_;
    has_state_ = true;
    ++state_receipt_.accepted;
  }

  // 2. Station.
  const sim::HandleState& handle = arm_.state();
  station::StationInput sin;
  sin.t = t;
  sin.X_MH = handle.X_MH;
  sin.V_H = handle.V_H;
  sin.tau_H = handle.tau_H;
  sin.feedback = has_feedback_ ? &last_feedback_ : nullptr;
  sin.feedback_received_t = feedback_received_t_;
  sin.vehicle_state = has_state_ ? &last_state_ : nullptr;
  if (!arm_sent_ && t >= config_.arm_at_s) {
    sin.command = station::OperatorCommand::kArm;
    arm_sent_ = true;
  }
  const station::StationOutput& sout = station_.step(sin);
  to_vehicle_.offer(sout.reference, t_ns);

  // 3. Operator and haptic device.
  arm_.set_grasped(operator_.grasping(t));
  const math::Wrench tau_act_H = operator_.active_wrench_H(t, handle);
  LockstepSample row;  // filled before the devices move: what each core saw this step
  row.t = t;
  copy_to(handle.X_MH.p, row.p_MH);
  math::quat_to_wxyz(math::Quat(handle.X_MH.R).normalized(), row.q_MH);
  copy_to(handle.V_H, row.V_H);
  copy_to(handle.tau_H, row.tau_H);
  arm_.step(dt, tau_act_H, sout.tau_fb_M);

  // 4. Vehicle.
  const sim::OmavState& x = omav_.state();
  const sim::ContactResult c =
      scenario_.wall ? sim::contact(*scenario_.wall, scenario_.tool, x) : sim::ContactResult{};
  vehicle::VehicleInput vin;
  vin.t = t;
  vin.reference = has_reference_ ? &last_reference_ : nullptr;
  vin.reference_received_t = reference_received_t_;
  vin.state.X_WS = x.X_WS;
  vin.state.v_W = x.v_W;
  vin.state.w_S = x.w_S;
  vin.wrench_ext_S = ft_.measure_at_com_S(c);
  vin.in_contact = c.in_contact;
  const vehicle::VehicleOutput& vout = vehicle_.step(vin);
  feedback_to_station_.offer(vout.feedback, t_ns);
  if (k_ % config_.vehicle_state_every == 0) state_to_station_.offer(vout.vehicle_state, t_ns);

  copy_to(sout.reference.v_ref_S, row.v_ref_S);
  copy_to(sout.reference.w_ref_S, row.w_ref_S);
  copy_to(sout.tau_fb_M, row.tau_fb_M);
  copy_to(sout.fb.interaction_M, row.tau_fb_ext_M);
  copy_to(x.X_WS.p, row.p_W_S);
  math::quat_to_wxyz(math::Quat(x.X_WS.R).normalized(), row.q_W_S);
  copy_to(x.v_W, row.v_W);
  copy_to(x.w_S, row.w_S);
  copy_to(c.tau_ext_S, row.tau_ext_S);
  copy_to(vout.u_S, row.u_S);
  row.in_contact = c.in_contact;
  row.station_mode = sout.mode;
  row.vehicle_mode = vout.mode;
  row.station_status = static_cast<std::uint8_t>(sout.status);
  row.vehicle_status = static_cast<std::uint8_t>(vout.status);
  row.pass_station_in_J = sout.passivity_port.energy_in_J;
  row.pass_station_out_J = sout.passivity_port.energy_out_J;
  row.pass_station_observed_J = sout.passivity.observed_J;
  row.pass_station_damping = sout.passivity.damping;
  row.pass_station_dissipated_J = sout.passivity_port.dissipated_J;
  row.pass_vehicle_in_J = vout.passivity_port.energy_in_J;
  row.pass_vehicle_out_J = vout.passivity_port.energy_out_J;
  row.pass_vehicle_observed_J = vout.passivity.observed_J;
  row.pass_vehicle_damping = vout.passivity.damping;
  row.pass_vehicle_dissipated_J = vout.passivity_port.dissipated_J;
  row.pass_drift_m = vout.passivity_drift.drift_S.head<3>().norm();

  // 5. Plant.
  omav_.step(dt, vout.u_S, c.tau_ext_S, vout.error);

  last_ = row;
  if (config_.record_trace) trace_.push_back(row);
  ++k_;
}

void LockstepRunner::run() {
  while (k_ < total_steps_) step();
}

namespace {
template <std::size_t N>
void put(std::ostream& o, const std::array<double, N>& a) {
  for (double v : a) o << ',' << v;
}
void header(std::ostream& o, const char* name, int n) {
  for (int i = 0; i < n; ++i) o << ',' << name << '_' << i;
}
}  // namespace

void LockstepRunner::write_csv(std::ostream& o) const {
  o << 't';
  header(o, "p_MH", 3);
  header(o, "q_MH", 4);
  header(o, "V_H", 6);
  header(o, "tau_H", 6);
  header(o, "v_ref_S", 3);
  header(o, "w_ref_S", 3);
  header(o, "tau_fb_M", 6);
  header(o, "tau_fb_ext_M", 6);
  header(o, "p_W_S", 3);
  header(o, "q_W_S", 4);
  header(o, "v_W", 3);
  header(o, "w_S", 3);
  header(o, "tau_ext_S", 6);
  header(o, "u_S", 6);
  o << ",in_contact,station_mode,vehicle_mode,station_status,vehicle_status"
    << ",pass_station_in_J,pass_station_out_J,pass_station_observed_J,pass_station_damping"
    << ",pass_station_dissipated_J,pass_vehicle_in_J,pass_vehicle_out_J"
    << ",pass_vehicle_observed_J,pass_vehicle_damping,pass_vehicle_dissipated_J,pass_drift_m\n";
  const auto old_precision = o.precision(17);
  for (const LockstepSample& r : trace_) {
    o << r.t;
    put(o, r.p_MH);
    put(o, r.q_MH);
    put(o, r.V_H);
    put(o, r.tau_H);
    put(o, r.v_ref_S);
    put(o, r.w_ref_S);
    put(o, r.tau_fb_M);
    put(o, r.tau_fb_ext_M);
    put(o, r.p_W_S);
    put(o, r.q_W_S);
    put(o, r.v_W);
    put(o, r.w_S);
    put(o, r.tau_ext_S);
    put(o, r.u_S);
    o << ',' << int(r.in_contact) << ',' << int(r.station_mode) << ',' << int(r.vehicle_mode)
      << ',' << int(r.station_status) << ',' << int(r.vehicle_status) << ',' << r.pass_station_in_J
      << ',' << r.pass_station_out_J << ',' << r.pass_station_observed_J << ','
      << r.pass_station_damping << ',' << r.pass_station_dissipated_J << ','
      << r.pass_vehicle_in_J << ',' << r.pass_vehicle_out_J << ',' << r.pass_vehicle_observed_J
      << ',' << r.pass_vehicle_damping << ',' << r.pass_vehicle_dissipated_J << ','
      << r.pass_drift_m << '\n';
  }
  o.precision(old_precision);
}

void LockstepRunner::write_csv(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  write_csv(f);
  f.flush();
  if (!f) throw std::runtime_error(path + ": write failed");
}

}  // namespace teleop::runtime
