#pragma once
// Lockstep runner: the whole teleoperation loop in ONE process on a virtual clock, no threads.
// StationCore + VehicleCore + simulated devices (operator on an admittance haptic arm; OMAV
// plant with a wall and an F/T sensor) + an in-process link: each stream goes through the
// impairment layer's pure model (link::ImpairmentModel, the same link::ImpairmentConfig the
// services read from link.impair.<stream>), so delay, jitter, loss (Bernoulli,
// Gilbert-Elliott), duplication, reordering and outages apply on the virtual clock.
// Deterministic for a seed and much faster than real time, so stability sweeps and
// acceptance tests run in seconds.
//
// Receivers behave like the services' validators: a sample not newer (by sequence) than the
// last accepted one on its stream -- a late duplicate or a reordered sample -- is rejected and
// counted; the newest accepted sample is kept (a KEEP_LAST 1 reader).
//
// Passivity (common/passivity, off by default): each core computes the energy flowing into
// the link at its port and sends it in its message (passivity_energy_J); the other side
// receives it with that stream's impairment.
//
// Order inside one step k (t = k dt):
//   1. deliver link samples due by t (reference to the vehicle; feedback/state to the station)
//   2. station reads the handle, steps, publishes a Reference
//   3. haptic arm renders tau_fb_M for dt with the operator's active wrench
//   4. vehicle measures (state, F/T at the CoM), steps, publishes Feedback (+ VehicleState
//      every vehicle_state_every steps)
//   5. OMAV plant advances dt under u_S and the true contact wrench
//   6. one LockstepSample is appended to the trace

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "link/impairment_model.hpp"
#include "msgs/messages.hpp"
#include "passivity/tdpa.hpp"
#include "sim/sim.hpp"
#include "station/station_core.hpp"
#include "vehicle/vehicle_core.hpp"

namespace teleop::runtime {

// One impairment config per stream, as in the services' link.impair.<stream> sections.
// Default: perfect links (pass-through; a sample sent in step k is received in step k + 1),
// each direction with its own seed.
struct LockstepLink {
  link::ImpairmentConfig reference;      // station -> vehicle
  link::ImpairmentConfig feedback;       // vehicle -> station
  link::ImpairmentConfig vehicle_state;  // vehicle -> station
  LockstepLink() {
    reference.seed = 0x5EF;
    feedback.seed = 0xFEED;
    vehicle_state.seed = 0x57A7E;
  }
};

struct LockstepConfig {
  double dt = 0.001;          // virtual period [s]
  double duration_s = 0.0;    // run length [s]; <= 0: the scenario's total duration
  LockstepLink link;
  int vehicle_state_every = 20;  // VehicleState period in steps (50 Hz at 1 kHz)
  double arm_at_s = 0.0;         // the operator presses "arm" at this time [s]
  // Seeds the operator noise and the F/T sensor noise (different streams).
  std::uint64_t seed = 1;
  // false: keep only the last sample (long sweeps, benchmarks); true: append every step.
  bool record_trace = true;
  station::StationParams station;
  // Vehicle core. Its impedance plant model (mass, J, saturation) and the OMAV's rendered
  // impedance are aligned with `omav` in the constructor; gravity is left to the plant's
  // flight controller (the sim's convention), so impedance.g_W is set to zero.
  vehicle::VehicleParams vehicle;
  sim::AdmittanceParams admittance;
  sim::OperatorParams human = sim::paper_like_operator();
  sim::OmavParams omav = rigid_body_omav();
  sim::FtSensorParams ft;

  // Enables a constant one-way delay on every stream (other impairment settings kept) [s].
  void set_delays(double station_to_vehicle_s, double vehicle_to_station_s) {
    link.reference.enabled = true;
    link.reference.delay_s = station_to_vehicle_s;
    link.feedback.enabled = true;
    link.feedback.delay_s = vehicle_to_station_s;
    link.vehicle_state.enabled = true;
    link.vehicle_state.delay_s = vehicle_to_station_s;
  }
  // Same passivity mode on both ports.
  void set_passivity(passivity::Mode mode) {
    station.passivity.mode = mode;
    vehicle.passivity.mode = mode;
  }

  static sim::OmavParams rigid_body_omav() {
    sim::OmavParams p;
    p.model = sim::OmavParams::kRigidBody;
    return p;
  }
};

// One row of the trace; plain arrays so a recorder can log it field by field.
struct LockstepSample {
  double t = 0.0;                      // virtual time [s]
  std::array<double, 3> p_MH{};        // handle position in M [m]
  std::array<double, 4> q_MH{};        // handle attitude H -> M [w,x,y,z]
  std::array<double, 6> V_H{};         // handle twist in H [m/s; rad/s]
  std::array<double, 6> tau_H{};       // human interaction wrench on the handle, in H [N; N m]
  std::array<double, 3> v_ref_S{};     // reference linear velocity sent, in Sref [m/s]
  std::array<double, 3> w_ref_S{};     // reference angular rate sent, in Sref [rad/s]
  std::array<double, 6> tau_fb_M{};    // feedback wrench rendered, in M [N; N m]
  std::array<double, 6> tau_fb_ext_M{};  // its interaction part, in M [N; N m]
  std::array<double, 3> p_W_S{};       // vehicle CoM position in W [m]
  std::array<double, 4> q_W_S{};       // vehicle attitude S -> W [w,x,y,z]
  std::array<double, 3> v_W{};         // vehicle CoM velocity in W [m/s]
  std::array<double, 3> w_S{};         // vehicle angular rate in S [rad/s]
  std::array<double, 6> tau_ext_S{};   // true contact wrench at the CoM, in S [N; N m]
  std::array<double, 6> u_S{};         // control wrench, in S [N; N m]
  bool in_contact = false;
  msgs::Mode station_mode = msgs::Mode::kHold;  // mode of the Reference sent
  msgs::Mode vehicle_mode = msgs::Mode::kHold;
  std::uint8_t station_status = 0;  // station::StationStatus
  std::uint8_t vehicle_status = 0;  // vehicle::VehicleStatus
  // Passivity telemetry (zero with the mode off). Station = feedback port, vehicle =
  // reference port; in/out cumulative [J], observed = remote in - local out [J], damping:
  // station alpha [N s/m], vehicle beta [m/(N s)], drift: |linear| reference drift [m].
  double pass_station_in_J = 0.0;
  double pass_station_out_J = 0.0;
  double pass_station_observed_J = 0.0;
  double pass_station_damping = 0.0;
  double pass_station_dissipated_J = 0.0;
  double pass_vehicle_in_J = 0.0;
  double pass_vehicle_out_J = 0.0;
  double pass_vehicle_observed_J = 0.0;
  double pass_vehicle_damping = 0.0;
  double pass_vehicle_dissipated_J = 0.0;
  double pass_drift_m = 0.0;
};

// Per-stream receipt counts at the receiver.
struct LockstepReceipt {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_stale = 0;  // not newer than the last accepted (duplicate, reordered)
};

class LockstepRunner {
 public:
  LockstepRunner(const LockstepConfig& config, sim::Scenario scenario);

  // Advances one period. Does not allocate in the runner itself (the trace is reserved for
  // the configured duration; steps past it grow the vector; record_trace = false keeps
  // none); the sim devices are sampled as they are.
  void step();
  // Steps until duration_s.
  void run();

  double time() const { return static_cast<double>(k_) * config_.dt; }
  std::int64_t steps_done() const { return k_; }
  std::int64_t total_steps() const { return total_steps_; }
  const std::vector<LockstepSample>& trace() const { return trace_; }
  const LockstepSample& last_sample() const { return last_; }
  const LockstepConfig& config() const { return config_; }
  const sim::Scenario& scenario() const { return scenario_; }
  const station::StationCore& station() const { return station_; }
  const vehicle::VehicleCore& vehicle() const { return vehicle_; }
  const sim::Omav& omav() const { return omav_; }
  const sim::HapticArm& arm() const { return arm_; }
  // What each stream's impairment did, and what its receiver accepted.
  const link::ImpairmentCounters& reference_link() const { return to_vehicle_.counters(); }
  const link::ImpairmentCounters& feedback_link() const { return feedback_to_station_.counters(); }
  const link::ImpairmentCounters& vehicle_state_link() const { return state_to_station_.counters(); }
  const LockstepReceipt& reference_receipt() const { return reference_receipt_; }
  const LockstepReceipt& feedback_receipt() const { return feedback_receipt_; }
  const LockstepReceipt& vehicle_state_receipt() const { return state_receipt_; }

  // CSV with one header line; doubles printed with 17 significant digits (round-trip exact).
  void write_csv(std::ostream& out) const;
  // Throws std::runtime_error "<path>: cannot open for writing" on failure.
  void write_csv(const std::string& path) const;

 private:
  static LockstepConfig aligned(LockstepConfig c);

  LockstepConfig config_;
  sim::Scenario scenario_;
  station::StationCore station_;
  vehicle::VehicleCore vehicle_;
  sim::SimulatedOperator operator_;
  sim::HapticArm arm_;
  sim::Omav omav_;
  sim::FtSensor ft_;
  link::ImpairmentModel<msgs::Reference> to_vehicle_;
  link::ImpairmentModel<msgs::Feedback> feedback_to_station_;
  link::ImpairmentModel<msgs::VehicleState> state_to_station_;
  link::TimeNs dt_ns_ = 0;
  std::int64_t total_steps_ = 0;
  std::int64_t k_ = 0;
  // Latest delivered samples and their receipt times.
  msgs::Reference last_reference_;
  bool has_reference_ = false;
  double reference_received_t_ = 0.0;
  msgs::Feedback last_feedback_;
  bool has_feedback_ = false;
  double feedback_received_t_ = 0.0;
  msgs::VehicleState last_state_;
  bool has_state_ = false;
  LockstepReceipt reference_receipt_, feedback_receipt_, state_receipt_;
  // Pop scratch (no allocation per step).
  msgs::Reference popped_reference_;
  msgs::Feedback popped_feedback_;
  msgs::VehicleState popped_state_;
  bool arm_sent_ = false;
  std::vector<LockstepSample> trace_;
  LockstepSample last_;
};

}  // namespace teleop::runtime
