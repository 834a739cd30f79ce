#include "station/decoupling.hpp"

#include <cmath>
#include <cstring>

namespace teleop::station {
namespace {

constexpr const char* kLockNames[] = {"free", "translation_only", "rotation_only", "x", "y",
                                      "z",    "roll",             "pitch",         "yaw"};

double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

double toward(double current, double target, double max_step) {
  if (target > current + max_step) return current + max_step;
  if (target < current - max_step) return current - max_step;
  return target;
}

}  // namespace

const char* to_string(AxisLock lock) {
  const auto i = static_cast<std::size_t>(lock);
  return i < sizeof(kLockNames) / sizeof(kLockNames[0]) ? kLockNames[i] : "unknown";
}

bool axis_lock_from_string(const char* name, AxisLock* lock) {
  if (name == nullptr) return false;
  for (std::size_t i = 0; i < sizeof(kLockNames) / sizeof(kLockNames[0]); ++i) {
    if (std::strcmp(name, kLockNames[i]) == 0) {
      *lock = static_cast<AxisLock>(i);
      return true;
    }
  }
  return false;
}

Vec6 locked_axes(AxisLock lock) {
  Vec6 l = Vec6::Zero();
  switch (lock) {
    case AxisLock::kFree: break;
    case AxisLock::kTranslationOnly: l.tail<3>().setOnes(); break;
    case AxisLock::kRotationOnly: l.head<3>().setOnes(); break;
    default: {
      const int free_axis = static_cast<int>(lock) - static_cast<int>(AxisLock::kX);
      l.setOnes();
      if (free_axis >= 0 && free_axis < 6) l[free_axis] = 0.0;
      break;
    }
  }
  return l;
}

Decoupler::Decoupler(const DecouplingParams& params) : params_(params) {
  if (params_.lock.enabled) status_.lock = params_.lock.initial;
}

bool Decoupler::set_lock(AxisLock lock) {
  if (!params_.lock.enabled) return false;
  if (static_cast<std::size_t>(lock) >= sizeof(kLockNames) / sizeof(kLockNames[0])) return false;
  status_.lock = lock;
  return true;
}

void Decoupler::reset_intent() {
  status_.level.setZero();
  status_.dominant_axis = -1;
  for (bool& s : snapped_) s = false;
  held_axis_ = -1;
  held_for_s_ = 0.0;
}

// Intent: filtered normalised levels, the dominant axis and how long it has dominated.
Decoupler::Intent Decoupler::update_intent(const Twist& command_Sref, double dt, bool engaged) {
  DecouplingStatus& st = status_;
  Intent in;
  const double alpha = dt / (params_.filter_time_s + dt);
  for (int i = 0; i < 6; ++i) {
    const double m = params_.scale[i] > 0.0 ? std::abs(command_Sref[i]) / params_.scale[i] : 0.0;
    st.level[i] += alpha * (m - st.level[i]);
    if (st.level[i] > in.level_max) {
      in.level_max = st.level[i];
      in.dominant = i;
    }
  }
  in.active = engaged && in.level_max >= params_.active_threshold;
  in.at_rest = !engaged || in.level_max < params_.rest_threshold;
  st.dominant_axis = in.active ? in.dominant : -1;
  if (in.active && in.dominant == held_axis_) {
    held_for_s_ += dt;
  } else {
    held_axis_ = in.active ? in.dominant : -1;
    held_for_s_ = 0.0;
  }
  in.stiffen = in.active && held_for_s_ >= params_.adaptive.engage_after_s;
  // A new dominant axis (from rest or from another axis) decides the snapped set afresh:
  // only axes already well up join it; the others must rise past exit_ratio to be let in.
  in.fresh = in.active && held_for_s_ == 0.0;
  return in;
}

// (b) snapping with hysteresis; (c) locks override. r: the axis's level relative to the
// dominant one.
void Decoupler::snap_axis(int i, const Intent& in, double r, bool locked, double weight_step) {
  DecouplingStatus& st = status_;
  bool& snapped = snapped_[i];
  if (!params_.snap.enabled || in.at_rest) {
    snapped = false;
  } else if (in.fresh) {
    snapped = !(i == in.dominant ||
                (r > params_.snap.exit_ratio && st.level[i] >= params_.active_threshold));
  } else if (in.active && r < params_.snap.enter_ratio) {
    snapped = true;
  } else if (in.active && r > params_.snap.exit_ratio &&
             st.level[i] >= params_.active_threshold) {
    snapped = false;
  }
  double w_target = snapped ? params_.snap.residual_gain : 1.0;
  if (locked) w_target = 0.0;
  st.command_weight[i] = toward(st.command_weight[i], w_target, weight_step);
}

// (a) adaptive stiffening, (c) lock spring: weights limited by the wrench rate, and the aid
// wrench they give on the handle offset e_M and velocity v_M (in M).
void Decoupler::aid_axis(int i, const Intent& in, double r, double locked, double e_M,
                         double v_M, double dt) {
  DecouplingStatus& st = status_;
  const auto& ad = params_.adaptive;
  const auto& lk = params_.lock;
  const double s_target =
      ad.enabled && in.stiffen && locked == 0.0
          ? clamp01((ad.ratio_soft - r) / (ad.ratio_soft - ad.ratio_stiff))
          : 0.0;
  const double l_target = locked;
  const double rate = params_.wrench_rate[i] > 0.0 ? params_.wrench_rate[i] * dt : 0.0;
  const double ad_gain = ad.K_extra[i] * std::abs(e_M) + ad.D_extra[i] * std::abs(v_M);
  const double lk_gain = lk.K[i] * std::abs(e_M) + lk.D[i] * std::abs(v_M);
  // A non-positive wrench_rate entry disables the limit (weights jump).
  st.stiffening[i] = toward(st.stiffening[i], s_target,
                            rate > 0.0 ? (ad_gain > 1e-12 ? rate / ad_gain : 1.0) : 1.0);
  st.lock_weight[i] = toward(st.lock_weight[i], l_target,
                             rate > 0.0 ? (lk_gain > 1e-12 ? rate / lk_gain : 1.0) : 1.0);
  st.tau_aid_M[i] = -(st.stiffening[i] * ad.K_extra[i] + st.lock_weight[i] * lk.K[i]) * e_M -
                    (st.stiffening[i] * ad.D_extra[i] + st.lock_weight[i] * lk.D[i]) * v_M;
}

Twist Decoupler::step(const Twist& command_Sref, const SE3& X_MH, const Twist& V_H, double dt,
                      bool engaged) {
  DecouplingStatus& st = status_;
  if (!(dt > 0.0) || !command_Sref.allFinite()) return command_Sref.cwiseProduct(st.command_weight);
  const Intent in = update_intent(command_Sref, dt, engaged);
  const Vec6 locked = engaged && params_.lock.enabled ? locked_axes(st.lock) : Vec6::Zero();
  // Handle offset and velocity in M, as the recentering spring of eq. (11) sees them.
  Vec6 e_M;
  e_M << X_MH.p, math::vee(X_MH.R);
  Vec6 v_M;
  v_M << X_MH.R * V_H.head<3>(), X_MH.R * V_H.tail<3>();
  const double weight_step = params_.weight_rate > 0.0 ? params_.weight_rate * dt : 1.0;
  for (int i = 0; i < 6; ++i) {
    const double r = in.active && in.level_max > 0.0 ? st.level[i] / in.level_max : 1.0;
    snap_axis(i, in, r, locked[i] > 0.0, weight_step);
    aid_axis(i, in, r, locked[i], e_M[i], v_M[i], dt);
  }
  return command_Sref.cwiseProduct(st.command_weight);
}

}  // namespace teleop::station
