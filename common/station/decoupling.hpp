#pragma once
// Decoupling aids of the station (beyond the paper, after its conclusion): the operator's
// effort leaks into axes they do not mean to move, so the station may
//   (a) adaptive recentering: stiffen (and damp) the axes far below the dominant one, so a
//       leaked effort displaces the handle less; relax them as the intent spreads;
//   (b) snapping: with hysteresis, drop the command of axes far below the dominant one (the
//       "dominant set": one axis for a single-axis motion, several for a diagonal);
//   (c) axis locks chosen by the operator at run time: translation only, rotation only, or
//       one axis; locked axes get no command and a stiff rendered spring.
// Each is switchable and they combine. Defaults: all off, i.e. the paper's plain method.
//
// Dominance is judged on normalised command magnitudes m_i = |u_i| / scale_i, low-passed;
// the relative level of axis i is r_i = m_i / max_j m_j, and nothing dominates while
// max_j m_j < active_threshold (the hand at rest: noise must not lock anything).
//
// Smoothness: command weights change at most weight_rate per second; the stiffness weights
// change at most so fast that the aid's rendered wrench changes by at most wrench_rate per
// second from the transition itself (the spring's own response to handle motion is physical
// and not limited). Pure, fixed-size, never allocates.

#include <cstdint>

#include "math/lie.hpp"

namespace teleop::station {

using math::SE3;
using math::Twist;
using math::Vec6;
using math::Wrench;

enum class AxisLock : std::uint8_t {
  kFree = 0,
  kTranslationOnly,  // rotation locked
  kRotationOnly,     // translation locked
  kX, kY, kZ, kRoll, kPitch, kYaw,  // only that axis free
};
// "free", "translation_only", "rotation_only", "x", "y", "z", "roll", "pitch", "yaw".
const char* to_string(AxisLock lock);
// Inverse of to_string(); false if the name is unknown.
bool axis_lock_from_string(const char* name, AxisLock* lock);
// 1 on the axes the lock holds, 0 on the free ones.
Vec6 locked_axes(AxisLock lock);

struct DecouplingParams {
  // Normalisation of the command per axis [m/s x3; rad/s x3] (about a typical hold).
  Vec6 scale = (Vec6() << 0.05, 0.05, 0.05, 0.25, 0.25, 0.25).finished();
  double filter_time_s = 0.05;    // low-pass time constant of m_i [s]
  double active_threshold = 0.2;  // max_j m_j below this: no axis dominates [-]
  // All m_j below this: the hand is at rest and sticky decisions (snapping) are forgotten [-].
  double rest_threshold = 0.08;

  struct Adaptive {
    bool enabled = false;
    // Axis i is fully stiffened when r_i <= ratio_stiff, fully relaxed when r_i >= ratio_soft,
    // linear in between (so stiffness follows how spread the intent is).
    double ratio_stiff = 0.35;
    double ratio_soft = 0.6;
    // Added to K_rec on a fully stiffened axis [N/m x3; N m/rad x3], with damping
    // [N s/m x3; N m s/rad x3] so the stiffer spring on the device mass stays well damped.
    Vec6 K_extra = (Vec6() << 450, 450, 450, 18, 18, 18).finished();
    Vec6 D_extra = (Vec6() << 60, 60, 60, 1.5, 1.5, 1.5).finished();
    // Stiffening starts only once the same axis has dominated this long [s]: a multi-axis
    // motion whose axes rise at different speeds (a translation and a slower wrist rotation)
    // must not be locked out by the stiffer spring before its slower axis has risen.
    double engage_after_s = 0.8;
  } adaptive;

  struct Snap {
    bool enabled = false;
    double enter_ratio = 0.5;  // an axis is snapped off when r_i falls below this [-]
    // ... and released when r_i rises above this and m_i itself is above active_threshold
    // (a leak left behind while the dominant axis returns to idle is not an intent) [-].
    // Snapped axes stay snapped while the dominant axis fades, until the hand is at rest.
    double exit_ratio = 0.65;
    double residual_gain = 0.0;  // command gain left on a snapped axis [-]
  } snap;

  struct Lock {
    bool enabled = false;  // accept the operator's lock commands
    AxisLock initial = AxisLock::kFree;  // lock in force at start (if enabled)
    // Rendered on locked axes so the hand feels the lock [N/m x3; N m/rad x3], [N s/m; N m s].
    Vec6 K = (Vec6() << 400, 400, 400, 15, 15, 15).finished();
    Vec6 D = (Vec6() << 50, 50, 50, 1.2, 1.2, 1.2).finished();
  } lock;

  double weight_rate = 5.0;  // max change of a command weight [1/s] (0 -> 1 in 0.2 s)
  // Max rate of change of the aid's rendered wrench caused by a transition [N/s x3; N m/s x3].
  Vec6 wrench_rate = (Vec6() << 100, 100, 100, 5, 5, 5).finished();
};

// What the aids are doing, for telemetry.
struct DecouplingStatus {
  AxisLock lock = AxisLock::kFree;
  int dominant_axis = -1;  // argmax m_i while active, else -1
  Vec6 level = Vec6::Zero();           // filtered m_i [-]
  Vec6 command_weight = Vec6::Ones();  // applied to the command per axis [-]
  Vec6 stiffening = Vec6::Zero();      // adaptive weight per axis, 0..1 [-]
  Vec6 lock_weight = Vec6::Zero();     // lock spring weight per axis, 0..1 [-]
  Wrench tau_aid_M = Wrench::Zero();   // extra wrench rendered, in M [N; N m]
};

class Decoupler {
 public:
  explicit Decoupler(const DecouplingParams& params = DecouplingParams{});

  // Operator command; ignored (returns false) unless locks are enabled.
  bool set_lock(AxisLock lock);
  // One step: shapes the command and computes the aid wrench.
  //   command_Sref: eq. (8)-(9) twist in Sref [m/s; rad/s]; X_MH: handle pose in M [m];
  //   V_H: handle twist in H [m/s; rad/s]; dt > 0 [s]; engaged: false while the station is
  //   disarmed, which eases every aid back to neutral at the same bounded rates.
  // Returns the shaped command; the aid wrench is status().tau_aid_M.
  Twist step(const Twist& command_Sref, const SE3& X_MH, const Twist& V_H, double dt,
             bool engaged = true);
  // Forgets the filtered intent (e.g. on arm), keeps the lock.
  void reset_intent();

  bool any_enabled() const {
    return params_.adaptive.enabled || params_.snap.enabled || params_.lock.enabled;
  }
  const DecouplingStatus& status() const { return status_; }
  const DecouplingParams& params() const { return params_; }

 private:
  // What step() learns of the operator's intent this cycle.
  struct Intent {
    double level_max = 0.0;
    int dominant = -1;
    bool active = false, at_rest = false, stiffen = false, fresh = false;
  };
  Intent update_intent(const Twist& command_Sref, double dt, bool engaged);
  void snap_axis(int i, const Intent& in, double r, bool locked, double weight_step);
  void aid_axis(int i, const Intent& in, double r, double locked, double e_M, double v_M,
                double dt);

  DecouplingParams params_;
  DecouplingStatus status_;
  bool snapped_[6] = {false, false, false, false, false, false};
  int held_axis_ = -1;      // dominant axis being timed for adaptive.engage_after_s
  double held_for_s_ = 0.0;  // [s]
};

}  // namespace teleop::station
