#pragma once
// Time-domain passivity for the delayed teleoperation link: a passivity observer (PO) and a
// passivity controller (PC, a variable damper) per link port, after Ryu/Hannaford with the
// delayed two-port formulation of Artigas et al. The link between the station and the vehicle
// is one two-port; each side observes only its own port:
//
//   station  (feedback port):  the link outputs the interaction wrench F_M rendered on the
//                              handle, and takes the commanded rate twist xi_cmd_Sref the station
//                              sends; power INTO the link  P_st = -F_M . xi_cmd_Sref
//   vehicle  (reference port): the link outputs the reference twist xi_ref_S the vehicle
//                              tracks, and takes the contact wrench f_S it measures;
//                              power INTO the link  P_veh = f_S . xi_ref_S
//
// Both sides integrate their port's power into E_in (P > 0) and E_out (P < 0, as a positive
// number) and send E_in to the other side (msgs::*::passivity_energy_J). The channel is
// passive iff, at each port, what has come out is no more than what went in at the other
// port some delay ago: W = E_in_remote(t - T) - E_out_local(t) >= 0. The other side's report
// arrives late (and lossy), so using the latest report is conservative. Whenever a step
// would drive W below zero the PC adds just enough damping to cancel the excess:
//   force port  (impedance type):   F' = F - alpha xi,   alpha >= 0 [N s/m]
//   flow port   (admittance type):  xi' = xi + beta f,   beta >= 0 [m/(N s)]
// The corrections are bounded by construction: |alpha xi| <= |F|, |beta f| <= |xi|.
//
// Energy reserve: strict TDPA (energy_reserve_J = 0) starves the vehicle at every contact
// onset: the station feels the force, and so puts energy in, only a round trip after the
// vehicle started pushing, and its report needs another one-way delay; the PC then blocks the
// push for that long, the handle keeps commanding, and the force overshoots as if the delay
// were doubled. A finite reserve E_0 on each port (budget = remote in + E_0 - local out) lets
// the first contact transient through; the link can then generate at most E_0 per port in
// total (passive with initial storage E_0), which is what stops a delay-driven oscillation,
// since it keeps generating energy.
//
// Why the commanded rate and not the handle's velocity at the station: under SE(3) rate
// control the vehicle moves with xi = v_max p_H, a function of the handle's POSITION. With the
// physical handle velocity as the flow, the rate mapping itself produces energy at zero delay
// (in steady contact the handle is still while the vehicle pushes), so a PC would forbid any
// contact force. With xi_cmd the undelayed link is lossless (P_st + P_veh = 0) and the PO sees
// exactly what the delay, jitter and loss add.
//
// Drift: the flow port's correction moves the vehicle's reference away from the station's
// (position drift). The vehicle accumulates it (drift_S, the integral of xi' - xi in Sref
// coordinates) and returns it at drift_return_rate out of contact whenever that fits in the
// energy budget; its magnitude is telemetry.
//
// Twists and wrenches are [linear; angular]; the dot products mix units the usual way
// ([N][m/s] + [N m][rad/s] = [W]). Pure functions on a params/state pair; no allocation.

#include <cstdint>
#include <string>

#include "math/lie.hpp"

namespace teleop::passivity {

using math::Twist;
using math::Vec6;
using math::Wrench;

enum class Mode : unsigned char {
  kOff = 0,      // nothing computed, outputs pass through, energies stay 0
  kObserve = 1,  // PO only: energies and W computed and sent, nothing modified
  kControl = 2,  // PO + PC: the variable damper keeps W >= 0
};

struct PassivityParams {
  Mode mode = Mode::kOff;
  // Below this norm of the quantity the damper would act along (f at the flow port, xi at
  // the force port) the PC leaves the step alone: its power is below noise [N or m/s].
  double min_norm = 1e-9;
  // Initial energy credit per port [J]; see above. Tuned on tests/stability (push-and-slide,
  // 10 N against a stiff wall through the default 40 N/m impedance, which stores
  // 1/2 f^2 / K_v = 1.25 J): 0.3-0.6 J gave the longest stable delays; 0 starves the first
  // contact (overshoot), >= 1 J leaves delay-driven ringing undamped too long.
  double energy_reserve_J = 0.6;
  // Vehicle only: rate at which drift is returned [1/s] (0 = never) and the fastest return
  // twist per axis [m/s; rad/s]; spent only when the energy budget allows, and only while
  // the contact wrench is below drift_return_max_wrench (norm, [N; N m] mixed): in contact
  // the drift is harmless under rate control (the operator integrates until the felt force
  // is right, wherever the reference is), and returning it would push into the contact.
  double drift_return_rate = 0.5;
  double drift_return_speed_max = 0.05;
  double drift_return_max_wrench = 1.0;
};

// "off" | "observe" | "control", for the services' config (passivity.mode).
std::string to_string(Mode mode);
// Throws std::invalid_argument "'<key>' = '<text>' must be one of off, observe, control".
Mode mode_from_string(const std::string& text, const std::string& key = "passivity.mode");
// The section the parameters sit in, under each side's own (`station.passivity`).
inline constexpr const char* kSectionKey = "passivity";
// Throws std::invalid_argument naming the key under `prefix` (keys from the parameter list,
// passivity/passivity_fields.hpp) and the rule, e.g.
// "station.passivity.energy_reserve_J = -1 must be >= 0".
void validate(const PassivityParams& params, const std::string& prefix = kSectionKey);

// One port's energy book-keeping; what persists between steps. Zero-initialised = no energy.
struct PortState {
  double energy_in_J = 0.0;    // cumulative energy into the link at this port [J] (sent)
  double energy_out_J = 0.0;   // cumulative energy out of the link at this port [J]
  double dissipated_J = 0.0;   // cumulative energy removed by the PC [J]
  std::uint64_t active_steps = 0;  // steps in which the PC acted
};

// What one step did; telemetry.
struct PortStep {
  double power_W = 0.0;     // into the link this step, after the PC [W]
  double observed_J = 0.0;  // W = remote E_in - local E_out after the step [J] (>= 0: passive)
  double damping = 0.0;     // alpha [N s/m] (force port) or beta [m/(N s)] (flow port); 0 = off
  double dissipated_J = 0.0;  // removed this step [J]
};

// Station side: the link outputs the wrench F_M (in M = S) and takes the twist xi_cmd_Sref.
//   F_link_M:   interaction wrench the link would render [N; N m]
//   xi_cmd_Sref: rate twist the station commands this step (what it sends), in Sref [m/s; rad/s]
//   remote_in_J: latest energy-in reported by the vehicle [J]
// Returns the wrench to render and fills *step. Never allocates; kOff returns F unchanged.
Wrench force_port_step(const PassivityParams& params, PortState& state, const Wrench& F_link_M,
                       const Twist& xi_cmd_Sref, double remote_in_J, double dt, PortStep* step);

// Vehicle side: the link outputs the twist xi_S (in Sref) and takes the wrench f_S.
//   xi_link_S:   reference twist received (possibly plus a drift return) [m/s; rad/s]
//   f_S:         measured contact wrench at the CoM [N; N m]
//   remote_in_J: latest energy-in reported by the station [J]
// Returns the twist to track and fills *step.
Twist flow_port_step(const PassivityParams& params, PortState& state, const Twist& xi_link_S,
                     const Wrench& f_S, double remote_in_J, double dt, PortStep* step);

// The vehicle's drift book-keeping on top of flow_port_step: the reference actually tracked
// is the station's reference moved by drift_S (body coordinates of Sref, [m; rad], applied
// as X_ref exp(drift)). Each step first proposes a return twist toward zero drift, lets the
// PC bound the sum, then integrates (xi' - xi_received) into the drift.
struct DriftState {
  Vec6 drift_S = Vec6::Zero();  // [m; rad]
  double max_drift_m = 0.0;     // largest |linear drift| seen [m]
  double max_drift_rad = 0.0;   // largest |angular drift| seen [rad]
};
Twist flow_port_step_with_drift(const PassivityParams& params, PortState& state,
                                DriftState& drift, const Twist& xi_received_S, const Wrench& f_S,
                                double remote_in_J, double dt, PortStep* step);

}  // namespace teleop::passivity
