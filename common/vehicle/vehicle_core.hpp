#pragma once
// The vehicle's teleoperation logic as one pure, allocation-free step: latest reference ->
// impedance control wrench (eq. 3-7), plus the Feedback (contact wrench at the CoM, eq. 12)
// and VehicleState to send back. No I/O, threads or heap.
//
// Modes. Starts in hold. Hold keeps the pose captured when hold was entered, with zero
// velocity reference. Track follows the reference, extrapolated with its own twist for the
// time it has been held here (so a few lost samples do not stall the reference). Watchdog:
// while tracking, a reference older than reference_timeout (vehicle clock) -> hold, counted
// in reference_timeouts. Leaving hold needs a track reference with an anchor_id different
// from the one last tracked (a re-arm): after a timeout the old anchor is stale and ignored,
// so the vehicle never jumps back to an old reference. A hold reference -> hold.
//
// Counters of accepted/rejected references come from the service's validator through
// note_reference_valid() / note_reference_rejected(); deadline events likewise.

#include <cstdint>

#include "control/impedance.hpp"
#include "msgs/messages.hpp"
#include "msgs/watchdog.hpp"
#include "passivity/tdpa.hpp"

namespace teleop::vehicle {

using math::SE3;
using math::Vec3;
using math::Wrench;

struct VehicleParams {
  std::uint32_t vehicle_id = 1;
  control::ImpedanceParams impedance;
  double reference_timeout = msgs::kWatchdogTimeoutS;  // [s] age of the last valid reference that forces hold
  bool extrapolate_reference = true;  // move the held reference with its twist
  // Leaving hold needs a reference that starts where the vehicle holds: a new anchor farther
  // than this from the held pose is refused (e.g. a restarted vehicle receiving the
  // references of a station still armed on the previous session).
  double arm_max_offset_m = 0.05;    // [m]
  double arm_max_offset_rad = 0.1;   // [rad]
  // Passivity controller on the reference port (passivity/tdpa.hpp); default off.
  passivity::PassivityParams passivity;
};

// What the state estimator delivers.
struct MeasuredState {
  SE3 X_WS;                  // pose of S (CoM) in W [m]
  Vec3 v_W = Vec3::Zero();   // CoM velocity in W [m/s]
  Vec3 w_S = Vec3::Zero();   // angular rate in S [rad/s]
};

enum class VehicleStatus : std::uint8_t {
  kOk = 0,
  kReferenceTimeout,   // this step the watchdog dropped track -> hold
  kStaleAnchorIgnored, // a track reference with the old anchor was ignored (hold kept)
  kAnchorTooFar,       // a new anchor far from the held pose was refused (hold kept)
  kSaturated,          // the control wrench hit a limit
  kInvalidInput,       // non-finite measurement: zero-twist hold wrench on the last good data
  kPlatformFault,      // the platform reported a fault: hold on the last good data, no arming
};

struct VehicleInput {
  double t = 0.0;                               // vehicle steady clock [s]
  const msgs::Reference* reference = nullptr;   // latest valid Reference, or none
  double reference_received_t = 0.0;            // vehicle clock when it was received [s]
  MeasuredState state;
  Wrench wrench_ext_S = Wrench::Zero();  // measured external wrench at the CoM in S [N; N m]
  bool in_contact = false;
  bool platform_ok = true;  // false: state estimate / sensor fault -> hold, refuse to arm
  Vec3 r_ST_S = Vec3::Zero();  // tool tip from the CoM, in S [m], as the platform defines it
                               // (zero: none known); sent in VehicleState for the station
};

struct VehicleOutput {
  Wrench u_S = Wrench::Zero();  // control wrench at the CoM in S [N; N m]
  control::TrackingError error;  // eq. (4)-(7) errors used this step
  msgs::Feedback feedback;
  msgs::VehicleState vehicle_state;
  msgs::Mode mode = msgs::Mode::kHold;
  VehicleStatus status = VehicleStatus::kOk;
  SE3 X_WSref;                           // reference pose used this step [m]
  Vec3 v_ref_W = Vec3::Zero();           // reference velocity used, in W [m/s]
  Vec3 w_ref_Sref = Vec3::Zero();           // reference rate used, in Sref [rad/s]
  // Passivity (all zero while params.passivity.mode is kOff).
  double passivity_energy_J = 0.0;  // cumulative energy into the link here (= in Feedback) [J]
  passivity::PortStep passivity;    // this step's power, observed energy W, damping
  passivity::PortState passivity_port;  // cumulative in/out/dissipated energy
  passivity::DriftState passivity_drift;  // reference drift caused by the PC [m; rad]
};

class VehicleCore {
 public:
  explicit VehicleCore(const VehicleParams& params = VehicleParams{});

  // One cycle. Never throws, never allocates.
  const VehicleOutput& step(const VehicleInput& in);

  void note_reference_valid() { ++state_.references_valid; }
  void note_reference_rejected() { ++state_.references_rejected; }
  void note_deadline_missed() { ++state_.deadline_missed; }

  const VehicleParams& params() const { return params_; }
  msgs::Mode mode() const { return state_.mode; }
  std::uint32_t anchor_id() const { return state_.anchor_id; }
  std::uint64_t reference_timeouts() const { return state_.reference_timeouts; }

 private:
  struct State {
    msgs::Mode mode = msgs::Mode::kHold;
    bool hold_pose_valid = false;
    SE3 X_WS_hold;
    std::uint32_t anchor_id = 0;  // anchor tracked, or last tracked (stale while holding)
    std::uint64_t feedback_sequence = 0;
    std::uint64_t state_sequence = 0;
    std::uint64_t references_valid = 0;
    std::uint64_t references_rejected = 0;
    std::uint64_t reference_timeouts = 0;
    std::uint64_t deadline_missed = 0;
    MeasuredState last_good;
    double last_t = 0.0;  // passivity: previous step time [s]
    bool has_last_t = false;
    VehicleOutput out;
  };

  void enter_hold(const SE3& X_WS);
  // The stages of step(), in order; each writes its part of state_.out.
  const msgs::Reference* update_mode(const VehicleInput& in, const SE3& X_WS, double* ref_age);
  void try_arm(const msgs::Reference& ref);
  void set_reference(const VehicleInput& in, const msgs::Reference* ref, double ref_age,
                     const Wrench& wrench_ext);
  void apply_passivity(const VehicleInput& in, const msgs::Reference& ref,
                       const Wrench& wrench_ext, SE3* X_ref, Vec3* v_ref_Sref, Vec3* w_ref_Sref);
  void run_impedance(const VehicleInput& in, const MeasuredState& x, const Wrench& wrench_ext,
                     bool measurement_ok);
  void write_feedback(const VehicleInput& in, const msgs::Reference* ref,
                      const Wrench& wrench_ext, std::int64_t stamp);
  void write_vehicle_state(const MeasuredState& x, const Wrench& wrench_ext, const Vec3& r_ST_S,
                           std::int64_t stamp);

  VehicleParams params_;
  State state_;
};

}  // namespace teleop::vehicle
