#include "synthetic_logs.hpp"

#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "log/recorder.hpp"
#include "log/signals.hpp"
#include "sim/contact.hpp"
#include "sim/ft_sensor.hpp"
#include "sim/haptic_arm.hpp"
#include "sim/omav.hpp"

namespace teleop::identify_test {
namespace {

namespace sig = log::signals;
using math::Mat3;
using math::Vec3;

// Per-axis sum of sines, log-spaced 0.1-3 Hz, random phases, peak bounded by the amplitude.
class Multisine {
 public:
  Multisine(const Vec6& amplitude, unsigned seed) : amp_(amplitude) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> phase(0, 2 * M_PI);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < kN; ++j) {
        f_[i][j] = 0.1 * std::pow(30.0, (j + i / 6.0) / (kN - 1));
        ph_[i][j] = phase(rng);
      }
  }
  Vec6 operator()(double t) const {
    Vec6 v = Vec6::Zero();
    const double ramp = std::min(1.0, t / 1.0);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < kN; ++j) v(i) += amp_(i) / kN * std::sin(2 * M_PI * f_[i][j] * t + ph_[i][j]);
    return ramp * v;
  }

 private:
  static constexpr int kN = 6;
  Vec6 amp_;
  double f_[6][kN], ph_[6][kN];
};

template <class T>
void record(log::Recorder& rec, log::ChannelId<T> ch, const T& s, std::int64_t t) {
  // The ring is sized for a real-time producer; a test writing as fast as it can waits.
  while (!rec.record(ch, s, t, t)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

sig::Twist twist(std::int64_t t, const Vec6& v) {
  sig::Twist s;
  s.stamp_ns = t;
  for (int i = 0; i < 6; ++i) s.twist[i] = v(i);
  return s;
}
sig::PoseError pose_error(std::int64_t t, const Vec6& e) {
  sig::PoseError s;
  s.stamp_ns = t;
  for (int i = 0; i < 3; ++i) s.e_p[i] = e(i), s.e_R[i] = e(3 + i);
  return s;
}
sig::Wrench wrench(std::int64_t t, const Vec6& v) {
  sig::Wrench s;
  s.stamp_ns = t;
  for (int i = 0; i < 6; ++i) s.wrench[i] = v(i);
  return s;
}
sig::Pose pose(std::int64_t t, const Vec3& p, const Mat3& R) {
  sig::Pose s;
  s.stamp_ns = t;
  for (int i = 0; i < 3; ++i) s.p[i] = p(i);
  math::quat_to_wxyz(math::Quat(R).normalized(), s.q);
  return s;
}

// Tick times: nominal period, each tick up to `jitter` late, one optional stall.
std::vector<std::int64_t> tick_times(double duration, double rate, double jitter, double stall_at, double stall,
                                     unsigned seed) {
  std::mt19937 rng(seed * 7 + 3);
  std::uniform_real_distribution<double> late(0.0, jitter);
  std::vector<std::int64_t> t;
  const double t0 = 1000.0;  // an arbitrary monotonic-clock origin [s]
  double shift = 0.0;
  for (long k = 0; k < static_cast<long>(duration * rate); ++k) {
    const double nominal = k / rate;
    if (stall_at >= 0 && shift == 0.0 && nominal >= stall_at) shift = stall;
    t.push_back(static_cast<std::int64_t>(std::llround((t0 + nominal + shift + (jitter > 0 ? late(rng) : 0.0)) * 1e9)));
  }
  return t;
}

}  // namespace

void write_station_log(const std::string& path, const StationLogSpec& spec) {
  log::RecorderOptions ro;
  ro.ring_capacity = 1 << 15;
  auto rec = log::Recorder::open(path, ro);
  const auto ch_pose = rec->add_channel<sig::Pose>("station/handle_pose_M");
  const auto ch_twist = rec->add_channel<sig::Twist>("station/handle_twist_H");
  const auto ch_human = rec->add_channel<sig::Wrench>("station/human_wrench_H");
  const auto ch_fb = rec->add_channel<sig::Wrench>("station/feedback_total_M");
  const auto ch_mode = rec->add_channel<sig::ModeSignal>("station/mode");

  sim::AdmittanceParams adm;
  adm.M_adm = spec.M_adm;
  adm.D_adm = spec.D_adm;
  sim::OperatorParams human;  // M_H = 1, D_H = 0 on every axis: rigidly coupled hand
  human.D_H = (Vec6() << 3, 3, 3, 0.2, 0.2, 0.2).finished();
  sim::HapticArm arm(adm, human);
  const Multisine act(spec.amplitude, spec.seed);

  const auto ticks = tick_times(spec.duration_s, spec.rate_hz, spec.jitter_s, spec.stall_at_s, spec.stall_s, spec.seed);
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const std::int64_t t = ticks[k];
    const sim::HandleState& s = arm.state();
    const Vec6 tau_act = act((t - ticks[0]) * 1e-9);
    Vec6 x;
    x << s.X_MH.p, 0.5 * math::vee<double>(Mat3(s.X_MH.R - s.X_MH.R.transpose()));
    const Vec6 tau_fb_M = -spec.K_rec.cwiseProduct(x);
    record(*rec, ch_pose, pose(t, s.X_MH.p, s.X_MH.R), t);
    record(*rec, ch_twist, twist(t, s.V_H), t);
    record(*rec, ch_human, wrench(t, s.tau_H), t);
    record(*rec, ch_fb, wrench(t, tau_fb_M), t);
    record(*rec, ch_mode, sig::ModeSignal{t, 1, 1}, t);
    if (k + 1 < ticks.size() && k > 0) {
      double left = std::min((t - ticks[k - 1]) * 1e-9, 0.1);
      while (left > 1e-9) {
        const double h = std::min(left, 0.001);
        arm.step(h, tau_act, tau_fb_M);
        left -= h;
      }
    }
  }
  if (!rec->close()) throw std::runtime_error(path + ": " + rec->stats().failure);
}

void write_vehicle_log(const std::string& path, const VehicleLogSpec& spec) {
  log::RecorderOptions ro;
  ro.ring_capacity = 1 << 15;
  auto rec = log::Recorder::open(path, ro);
  const auto ch_pose = rec->add_channel<sig::Pose>("vehicle/pose_W");
  const auto ch_twist = rec->add_channel<sig::Twist>("vehicle/twist");
  const auto ch_contact = rec->add_channel<sig::Wrench>("vehicle/wrench_ext_S");
  const auto ch_ep = rec->add_channel<sig::PoseError>("vehicle/tracking_error_pose_S");
  const auto ch_et = rec->add_channel<sig::Twist>("vehicle/tracking_error_twist_S");
  const auto ch_mode = rec->add_channel<sig::ModeSignal>("vehicle/mode");

  sim::OmavParams op;
  op.M_v = spec.M_v;
  op.D_v = spec.D_v;
  op.K_v = spec.K_v;
  op.model = sim::OmavParams::kIdealImpedance;
  sim::OmavState s0;
  s0.X_WS.p = Vec3(0, 0, 1.5);
  sim::Omav omav(op, s0);
  // External wrench "from contact" and the rate-control reference twist (in Sref).
  const Multisine wrench_ext((Vec6() << 3, 3, 3, 0.3, 0.3, 0.3).finished(), spec.seed);
  const Multisine ref_twist((Vec6() << 0.15, 0.15, 0.15, 0.3, 0.3, 0.3).finished(), spec.seed + 11);
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  sim::WallParams wall;
  wall.point_W = Vec3(0.605, 0, 1.5);
  wall.mu_coulomb = 0.5;
  sim::ToolParams tool;
  tool.r_ST_S = Vec3(0.6, 0, -0.12);
  sim::FtSensorParams ftp;
  ftp.noise_force_N = spec.ft_noise_force_N;
  ftp.noise_torque_Nm = spec.ft_noise_torque_Nm;
  ftp.seed = spec.seed;
  sim::FtSensor ft(ftp, tool);
  // Pressed in and out of the wall along x (about +-2 N), sliding along y, z and turning.
  const Vec6 contact_twist = (Vec6() << 0.02, 0.1, 0.1, 0.2, 0.2, 0.2).finished();
  const Multisine wall_twist(contact_twist, spec.seed + 11);

  math::SE3 X_ref = s0.X_WS;
  const auto ticks = tick_times(spec.duration_s, spec.rate_hz, spec.jitter_s, -1.0, 0.0, spec.seed);
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const std::int64_t t = ticks[k];
    const double ts = (t - ticks[0]) * 1e-9;
    const bool hold = ts >= spec.hold_from_s && ts < spec.hold_to_s;
    const Vec6 xi = (spec.moving_reference && !hold) ? (spec.wall_contact ? wall_twist(ts) : ref_twist(ts))
                                                     : Vec6::Zero();
    const Vec3 v_ref_W = X_ref.R * xi.head<3>();
    const Vec3 w_ref = xi.tail<3>();
    sim::ContactResult touch;
    if (spec.wall_contact) touch = sim::contact(wall, tool, omav.state());
    const Vec6 tau_true = spec.wall_contact ? touch.wrench_ext_S : wrench_ext(ts);
    Vec6 tau_meas = tau_true;
    if (spec.wall_contact)
      tau_meas = ft.measure_at_com_S(touch);
    else
      for (int i = 0; i < 6; ++i) tau_meas(i) += (i < 3 ? spec.ft_noise_force_N : spec.ft_noise_torque_Nm) * n01(rng);
    const sim::OmavState& s = omav.state();
    const control::TrackingError e = sim::tracking_error(s, X_ref, v_ref_W, w_ref);
    Vec6 tw;
    tw << s.v_W, s.w_S;
    record(*rec, ch_pose, pose(t, s.X_WS.p, s.X_WS.R), t);
    record(*rec, ch_twist, twist(t, tw), t);
    record(*rec, ch_contact, wrench(t, tau_meas), t);
    record(*rec, ch_ep, pose_error(t, e.pose()), t);
    record(*rec, ch_et, twist(t, e.twist()), t);
    record(*rec, ch_mode, sig::ModeSignal{t, static_cast<std::uint8_t>(hold ? 0 : 1), 1}, t);
    if (k > 0) {
      // As the simulated vehicle: the last tick interval in 1 ms sub-steps, later sub-steps
      // with the error of the advanced state; the reference moves on with its twist.
      double left = std::min((t - ticks[k - 1]) * 1e-9, 0.1);
      bool first = true;
      while (left > 1e-9) {
        const double h = std::min(left, 0.001);
        const control::TrackingError eh =
            first ? e : sim::tracking_error(omav.state(), X_ref, X_ref.R * xi.head<3>(), w_ref);
        const Vec6 tau_h = first || !spec.wall_contact ? tau_true : Vec6(sim::contact(wall, tool, omav.state()).wrench_ext_S);
        omav.step(h, Vec6::Zero(), tau_h, eh);
        X_ref = math::integrate_body<double>(X_ref, xi, h);
        left -= h;
        first = false;
      }
    }
  }
  if (!rec->close()) throw std::runtime_error(path + ": " + rec->stats().failure);
}

}  // namespace teleop::identify_test
