// The shipped push-and-slide scenario run in closed loop through all simulated devices, with
// a minimal rate-control station (eq. 8-12 written out here, the real ones live in
// common/control and common/station). It checks the scenario does what its comments say and
// that the devices together reproduce the paper's observations (Fig. 6).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "sim/sim.hpp"

namespace teleop::sim {
namespace {

constexpr double kDt = 1e-3;

struct Sample {
  double t;
  ContactResult c;
  Vec3 p_H_M;
  OmavState vehicle;
};

std::vector<Sample> run_push_and_slide(const OperatorParams& human, OmavParams::Model model) {
  const char* root = std::getenv("TELEOP_SOURCE_DIR");
  const Scenario s = load_scenario(std::string(root != nullptr ? root : TELEOP_SOURCE_DIR_FALLBACK) +
                                   "/deploy/scenarios/push_and_slide.yaml");
  SimulatedOperator op(human, s);
  HapticArm arm(AdmittanceParams{}, human);
  OmavParams vp;
  vp.model = model;
  Omav omav(vp, *s.initial_vehicle);
  FtSensorParams sp;
  sp.noise_force_N = 0.0;
  sp.noise_torque_Nm = 0.0;
  FtSensor sensor(sp, s.tool);
  math::SE3 X_ref = s.initial_vehicle->X_WS;

  std::vector<Sample> out;
  const int n = static_cast<int>(total_duration_s(s) / kDt);
  out.reserve(n);
  Wrench tau_fb_M = Wrench::Zero();
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    arm.set_grasped(op.grasping(t));
    const HandleState& h = arm.step(kDt, op.active_wrench_H(t, arm.state()), tau_fb_M);
    // Eq. (8), (9) with v_max = w_max = 1 /s; the twist is in Sref.
    const Vec3 rot_H = 0.5 * math::vee<double>(math::Mat3(h.X_MH.R - h.X_MH.R.transpose()));
    Twist xi_ref;
    xi_ref << h.X_MH.p, rot_H;
    const control::TrackingError e =
        tracking_error(omav.state(), X_ref, X_ref.R * xi_ref.head<3>(), xi_ref.tail<3>());
    const ContactResult c = contact(*s.wall, s.tool, omav.state());
    // A plain impedance controller for the rigid-body model: eq. (3) solved for u.
    Wrench u = -vp.D_v.cwiseProduct(e.twist()) - vp.K_v.cwiseProduct(e.pose());
    omav.step(kDt, u, c.tau_ext_S, e);
    X_ref = math::integrate_body<double>(X_ref, xi_ref, kDt);
    // Eq. (10)-(12): recentering plus the measured contact wrench at the CoM.
    tau_fb_M << -50.0 * h.X_MH.p, -2.0 * rot_H;
    tau_fb_M += sensor.measure_at_com_S(c);
    out.push_back({t, c, h.X_MH.p, omav.state()});
  }
  return out;
}

double mean(const std::vector<Sample>& run, double t0, double t1, double (*f)(const Sample&)) {
  double sum = 0.0;
  int n = 0;
  for (const Sample& s : run) {
    if (s.t >= t0 && s.t < t1) {
      sum += f(s);
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

bool always(const std::vector<Sample>& run, double t0, double t1, bool (*f)(const Sample&)) {
  for (const Sample& s : run) {
    if (s.t >= t0 && s.t < t1 && !f(s)) return false;
  }
  return true;
}

void check_push_and_slide(const std::vector<Sample>& run) {
  if (std::getenv("SIM_TRACE") != nullptr) {
    for (std::size_t i = 0; i < run.size(); i += 500) {
      const Sample& s = run[i];
      std::printf("t %5.1f c %d f %6.2f %6.2f %6.2f tq_y %6.2f pH %6.3f %6.3f %6.3f vtip_z %6.3f p %6.3f %6.3f pen %.4f\n",
                  s.t, s.c.in_contact, s.c.tau_ext_S[0], s.c.tau_ext_S[1], s.c.tau_ext_S[2],
                  s.c.tau_ext_S[4], s.p_H_M.x(), s.p_H_M.y(), s.p_H_M.z(), s.c.v_tip_W.z(),
                  s.vehicle.X_WS.p.x(), s.vehicle.X_WS.p.z(), s.c.penetration_m);
    }
  }
  // Free flight during the first part of the approach, in contact while pushing and sliding.
  EXPECT_TRUE(always(run, 0.0, 8.0, [](const Sample& s) { return !s.c.in_contact; }));
  EXPECT_TRUE(always(run, 15.0, 34.0, [](const Sample& s) { return s.c.in_contact; }));
  // Steady push: the handle is back near idle and the felt contact force is the human's 6 N.
  const double f_x = mean(run, 16.0, 18.0, [](const Sample& s) { return s.c.tau_ext_S[0]; });
  EXPECT_NEAR(f_x, -6.0, 0.6);
  EXPECT_LT(std::abs(mean(run, 16.0, 18.0, [](const Sample& s) { return s.p_H_M.x(); })), 0.01);
  // Sliding up then down along z_W ...
  EXPECT_GT(mean(run, 20.0, 24.0, [](const Sample& s) { return s.c.v_tip_W.z(); }), 0.01);
  EXPECT_LT(mean(run, 28.0, 32.0, [](const Sample& s) { return s.c.v_tip_W.z(); }), -0.01);
  // ... friction gives a feedback torque about y_S, positive going up, negative going down.
  EXPECT_GT(mean(run, 20.0, 24.0, [](const Sample& s) { return s.c.tau_ext_S[4]; }), 0.3);
  EXPECT_LT(mean(run, 28.0, 32.0, [](const Sample& s) { return s.c.tau_ext_S[4]; }), -0.3);
  // Retracted at the end.
  EXPECT_TRUE(always(run, 42.0, 48.0, [](const Sample& s) { return !s.c.in_contact; }));
}

TEST(PushAndSlide, IdealImpedancePerfectOperator) {
  check_push_and_slide(run_push_and_slide(perfect_operator(), OmavParams::kIdealImpedance));
}

TEST(PushAndSlide, RigidBodyPaperLikeOperator) {
  check_push_and_slide(run_push_and_slide(paper_like_operator(), OmavParams::kRigidBody));
}

}  // namespace
}  // namespace teleop::sim
