#pragma once
// The station's teleoperation logic as one pure, allocation-free step: handle pose -> SE(3)
// rate-control reference (eq. 8-9), and vehicle feedback -> wrench rendered on the handle
// (eq. 10-12), with arming/anchoring and a feedback watchdog. No I/O, threads or heap: the
// same object runs under the real-time runner (DDS) and the lockstep runner (virtual time).
//
// Arming needs a two-way link. An arm request is latched (the station keeps sending hold)
// until the vehicle demonstrably hears the station: a Feedback received within
// feedback_timeout that echoes a Reference this core sent (its stamp between our first
// reference's and now), which the vehicle had received at most feedback_timeout before
// sending the echo. A VehicleState alone proves only the vehicle -> station direction; a
// reference outage shows as an echo the vehicle has held for longer. Until then the status
// says why (kWaitingForVehicleState, kWaitingForEcho). Arming anchors X_WSref at the
// reference pose the vehicle reports it holds (no jump) with a fresh anchor_id (greater than
// any the vehicle reported, so a restarted station never reuses an anchor the vehicle holds
// as stale). Once the vehicle has confirmed tracking our anchor, a VehicleState in hold means
// it stopped on its own (e.g. its reference watchdog): the station disarms and must be
// re-armed, which re-anchors at the then current vehicle pose and waits for the echo again.
//
// Command from rest: the handle's command is scaled by a gain that is 0 until the vehicle
// reports tracking our anchor (kWaitingForTrack) and then rises linearly to 1 over
// arm_ramp_s, so a deflection built up while waiting never steps the commanded speed. While
// armed, an echo lost for longer than feedback_timeout (no fresh Feedback, or only ones
// echoing a reference the vehicle has held longer than that) puts the gain back to 0; it
// ramps again from 0 once the echo is fresh (the same rule after a link outage). A shorter
// gap (single lost or jittered samples) holds the gain where it is.
//
// Feedback watchdog (station clock, age = t - time the last valid Feedback was received):
//   age <= feedback_ramp_start           gain 1
//   ramp_start < age < feedback_timeout  gain falls linearly
//   age >= feedback_timeout              gain 0 (status kFeedbackLost)
// Defaults: the ramp starts once feedback is older than one period (1 ms) plus 1 ms of
// jitter allowance, and the interaction wrench is zero 100 ms after the last feedback.

#include <cstdint>
#include <limits>

#include "control/feedback.hpp"
#include "control/reference.hpp"
#include "msgs/messages.hpp"
#include "msgs/watchdog.hpp"
#include "passivity/tdpa.hpp"  // passivity hook
#include "station/coupling_metrics.hpp"
#include "station/delay_scaling.hpp"
#include "station/decoupling.hpp"

namespace teleop::station {

using math::SE3;
using math::Twist;
using math::Wrench;

struct StationParams {
  std::uint32_t vehicle_id = 1;
  control::RateControlParams rate;
  control::FeedbackParams feedback;
  double feedback_ramp_start = 0.002;  // [s] age at which the interaction part starts fading
  double feedback_timeout = msgs::kWatchdogTimeoutS;  // [s] age at which it is zero; also the echo's freshness bound
  double arm_ramp_s = 0.5;  // [s] command gain 0 -> 1 once the vehicle tracks (0: no ramp)
  // Passivity controller on the feedback port (passivity/tdpa.hpp); default off.
  passivity::PassivityParams passivity;
  // Slows the rate command at a long round trip (delay_scaling.hpp); default off.
  DelayScalingParams delay_scaling;
  // Decoupling aids (decoupling.hpp; default all off = the paper's method) and the online
  // coupling meter (coupling_metrics.hpp) fed with the reference twist while armed.
  DecouplingParams decoupling;
  CouplingMeterParams coupling_meter;
};

enum class OperatorCommand : std::uint8_t { kNone = 0, kArm, kDisarm };

enum class StationStatus : std::uint8_t {
  kOk = 0,
  kWaitingForVehicleState,  // armed requested, no VehicleState yet
  kFeedbackStale,           // interaction wrench being ramped down
  kFeedbackLost,            // interaction wrench zero (or never received)
  kVehicleHeld,             // vehicle dropped to hold while armed: disarmed, re-arm needed
  kInvalidInput,            // non-finite handle pose or dt <= 0: reference frozen, feedback zero
  kWaitingForEcho,          // arm requested (or armed): no fresh echo of our references
  kWaitingForTrack,         // armed: the vehicle does not track our anchor yet, command zero
};

// Stable lower-case name ("ok", "waiting_for_echo", ...) for logs and summaries.
const char* to_string(StationStatus s);

struct StationInput {
  double t = 0.0;         // station steady clock [s]
  SE3 X_MH;               // handle pose in its idle frame M [m]
  Twist V_H = Twist::Zero();    // handle twist in H [m/s; rad/s]
  Wrench tau_H = Wrench::Zero();  // human wrench on the handle in H [N; N m], telemetry only
  const msgs::Feedback* feedback = nullptr;  // latest valid Feedback, or none
  double feedback_received_t = 0.0;          // station clock when it was received [s]
  const msgs::VehicleState* vehicle_state = nullptr;  // latest valid VehicleState, or none
  OperatorCommand command = OperatorCommand::kNone;
  // Axis lock request from the operator (decoupling aid (c)); applied when set_axis_lock.
  bool set_axis_lock = false;
  AxisLock axis_lock = AxisLock::kFree;
  // Which axis the operator means, when a simulator knows (0..5, kNoIntent); kUnknownIntent
  // lets the coupling meter detect it from the dominant command.
  int intended_axis = kUnknownIntent;
};

struct StationOutput {
  msgs::Reference reference;       // to publish this cycle
  control::FeedbackWrenches fb;    // parts and clamped total, in M [N; N m]
  // What the handle must render [N; N m]: fb.total_M, plus the decoupling aid wrench
  // (decoupling.tau_aid_M) when an aid is on, clamped to the feedback limits.
  Wrench tau_fb_M = Wrench::Zero();
  DecouplingStatus decoupling;  // what the aids did this cycle
  double feedback_gain = 0.0;      // watchdog gain applied to the interaction part [-]
  double feedback_age = -1.0;      // [s], -1 when no feedback yet
  double round_trip = -1.0;        // reference stamp -> feedback receipt minus vehicle hold [s]
  DelayScalingState delay;         // round-trip estimate and the scale applied to the command
  // The vehicle echoes our references: a Feedback within feedback_timeout echoing one of ours
  // that the vehicle had held for at most feedback_timeout.
  bool vehicle_hears = false;
  double command_gain = 0.0;       // arming ramp applied to the handle's command [-]
  // Passivity (all zero while params.passivity.mode is kOff).
  double passivity_energy_J = 0.0;      // cumulative energy into the link here (= in Reference) [J]
  passivity::PortStep passivity;        // this step's power, observed energy W, damping
  passivity::PortState passivity_port;  // cumulative in/out/dissipated energy
  msgs::Mode mode = msgs::Mode::kHold;
  StationStatus status = StationStatus::kOk;
};

class StationCore {
 public:
  explicit StationCore(const StationParams& params = StationParams{});

  // One cycle. Never throws, never allocates.
  const StationOutput& step(const StationInput& in);

  const StationParams& params() const { return params_; }
  bool armed() const { return state_.armed; }
  bool arm_pending() const { return state_.arm_pending; }
  bool vehicle_tracking() const { return state_.armed && state_.vehicle_confirmed; }
  std::uint32_t anchor_id() const { return state_.anchor_id; }
  const control::ReferenceState& reference_state() const { return state_.ref; }
  // Online coupling of the sent reference twist (segments while armed).
  const CouplingMeter& coupling() const { return meter_; }
  AxisLock axis_lock() const { return decoupler_.status().lock; }
  const StationOutput& last_output() const { return state_.out; }

 private:
  struct State {
    bool armed = false;
    bool arm_pending = false;
    bool vehicle_confirmed = false;  // vehicle reported track with our anchor
    std::int64_t first_stamp_ns = -1;  // stamp of the first reference this core sent [ns]
    double command_gain = 0.0;       // arming ramp, 0..1
    double last_heard_t = -std::numeric_limits<double>::infinity();  // receipt of the last good echo [s]
    std::uint64_t last_state_sequence = 0;  // of the last VehicleState seen
    std::uint32_t anchor_id = 0;
    std::uint64_t sequence = 0;
    double last_t = 0.0;
    bool has_last_t = false;
    control::ReferenceState ref;
    StationOutput out;
  };

  void arm(const msgs::VehicleState& vs);
  void handle_command(const StationInput& in, StationOutput& out);
  bool vehicle_hears(const StationInput& in, double feedback_age) const;
  void step_command_gain(const StationInput& in, double dt, bool heard);
  double watchdog_gain(double age) const;
  // The stages of step(), in order; each writes its part of state_.out.
  void follow_vehicle_state(const StationInput& in, StationOutput& out);
  double measure_delay(const StationInput& in, StationOutput& out, bool input_ok, double dt);
  void integrate_reference(const StationInput& in, StationOutput& out, bool input_ok, double dt,
                           double scale);
  void write_reference(const StationInput& in, StationOutput& out);
  void render_feedback(const StationInput& in, StationOutput& out, bool input_ok, double dt);
  void apply_passivity(const StationInput& in, StationOutput& out, double dt);
  // Decoupling: shapes the eq. (8)-(9) command; the aid wrench goes into render_aid().
  math::Twist decouple(const StationInput& in, const math::Twist& command, double dt);
  void render_aid(StationOutput& out, bool input_ok);
  void meter_coupling(const StationInput& in);

  StationParams params_;
  State state_;
  Decoupler decoupler_;
  CouplingMeter meter_;
};

}  // namespace teleop::station
