// The MuJoCo vehicle (platform.backend: mujoco) against the analytic rigid-body plant on the
// same scenarios, in lockstep: the first rung of the validation ladder (realism off: no motor
// lag, no servo slew limit, true state, unsaturated thrust), then the realism on for
// determinism and a non-planar structure (docs/mujoco.md).

#include "lockstep_host.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "devices/mujoco/mujoco_vehicle.hpp"

namespace teleop::service {
namespace {

using Layer = std::pair<std::string, std::string>;

// A structure file of the test's own, as a user would bring one.
std::string write_structure(const std::string& name, const std::string& geoms) {
  const auto path = std::filesystem::temp_directory_path() / ("teleop_ladder_" + name + ".xml");
  std::ofstream(path) << "<mujoco model=\"" << name << "\"><worldbody>" << geoms << "</worldbody></mujoco>\n";
  return path.string();
}

// The shipped overlay (deploy/config/vehicle_mujoco.yaml) on `structure` instead of its whiteboard.
std::vector<Layer> mujoco_on(const std::string& structure) {
  return {deployed_layer("vehicle_mujoco.yaml"), {"structure.yaml", "platform: {mujoco: {structure: " + structure + "}}\n"}};
}
std::vector<Layer> with(std::vector<Layer> layers, const std::vector<Layer>& more) {
  layers.insert(layers.end(), more.begin(), more.end());
  return layers;
}

const Layer kRealismOff{"realism_off.yaml", R"(
platform:
  mujoco:
    motor: {lag: false, thrust_max_N: 1000}
    servo: {slew_limit: false, torque_max_Nm: 100}
    estimator: {enabled: false}
    ft_sensor: {noise_force_N: 0, noise_torque_Nm: 0}
)"};

// The analytic rigid body with the MuJoCo vehicle's mass and inertia (the overlay's
// vehicle.model), unsaturated, no F/T noise.
Layer rigid_body(const std::string& wall) {
  return {"rigid.yaml", "vehicle: {model: {inertia: [0.0908, 0.1236, 0.2057]}}\n"
                        "platform:\n  backend: simulated\n  simulated:\n"
                        "    plant: {model: rigid_body, wrench_max: [1000, 1000, 1000, 100, 100, 100]}\n"
                        "    ft_sensor: {noise_force_N: 0, noise_torque_Nm: 0}\n"
                        "    world: {name: ladder, " + wall + "tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]},"
                        " start: {p_W: [0, 0, 1.5]}}\n"};
}

const Layer kPerfectOperator{"operator.yaml", "haptic: {simulated: {operator: {model: perfect, seed: 1}}}\n"};
const Layer kTranslationOnly{"rate.yaml", "rate_control: {w_max: 0}\n"};

// 10 s of free flight: translate along x, y, z and rotate about z.
const Layer kFlight{"flight.yaml", R"(
haptic:
  simulated:
    scenario:
      name: ladder_flight
      duration_s: 10
      intents:
        - {start_s: 0.5, end_s: 3, kind: hold_displacement, axis: 0, value: 0.05, ramp_s: 0.5}
        - {start_s: 3, end_s: 5.5, kind: hold_displacement, axis: 1, value: -0.05, ramp_s: 0.5}
        - {start_s: 5.5, end_s: 7.5, kind: hold_displacement, axis: 2, value: 0.05, ramp_s: 0.5}
        - {start_s: 7.5, end_s: 10, kind: hold_displacement, axis: 5, value: 0.3, ramp_s: 0.5}
)"};

// The lockstep test's push-and-slide: wall 0.1 m ahead of the tip, 10 N, then slide up, down.
const Layer kPushSlide{"push.yaml", R"(
haptic:
  simulated:
    scenario:
      name: ladder_push_slide
      duration_s: 30
      intents:
        - {start_s: 1, end_s: 20, kind: push, axis: 0, value: 10, ramp_s: 0.5}
        - {start_s: 20, end_s: 25, kind: push, direction: [1, 0, 1, 0, 0, 0], value: 10, ramp_s: 0.3}
        - {start_s: 25, end_s: 30, kind: push, direction: [1, 0, -1, 0, 0, 0], value: 10, ramp_s: 0.3}
)"};

std::unique_ptr<LockstepHost> run(std::vector<Layer> station, std::vector<Layer> vehicle) {
  LockstepOverrides o{std::move(station), std::move(vehicle)};
  print_overrides(stdout, o);
  auto host = std::make_unique<LockstepHost>(o);
  host->run(120.0);
  return host;
}

double arm_time(const std::vector<LockstepSample>& tr) {
  for (const auto& r : tr)
    if (r.station_mode == msgs::Mode::kTrack) return r.t;
  return -1.0;
}

template <class F>
double mean_over(const std::vector<LockstepSample>& tr, double t0, double t1, F f) {
  const double ta = arm_time(tr);
  double sum = 0.0;
  int n = 0;
  for (const auto& r : tr)
    if (r.t >= ta + t0 && r.t < ta + t1) sum += f(r), ++n;
  return n ? sum / n : NAN;
}

const devices::MujocoVehicle& mujoco(const LockstepHost& h) {
  return dynamic_cast<const devices::MujocoVehicle&>(h.vehicle().platform());
}

// Rung 1, free flight: the same station, the same scenario, the same impedance law; the
// MuJoCo vehicle's pose stays within 1 mm of the rigid body's (the issue's tolerance).
TEST(MujocoLadder, FreeFlightPoseWithin1mmOfTheRigidBody) {
  const auto free = write_structure("free", "");
  const auto mj = run({kFlight, kPerfectOperator}, with(mujoco_on(free), {kRealismOff}));
  const auto rb = run({kFlight, kPerfectOperator}, {rigid_body("")});
  const auto& a = mj->trace();
  const auto& b = rb->trace();
  ASSERT_EQ(a.size(), b.size());
  double max_dp = 0.0, max_dR = 0.0, travel = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d pa(a[i].p_WS.data()), pb(b[i].p_WS.data());
    max_dp = std::max(max_dp, (pa - pb).norm());
    travel = std::max(travel, (pb - Eigen::Vector3d(0, 0, 1.5)).norm());
    const math::Quat qa = math::quat_from_wxyz(a[i].q_WS), qb = math::quat_from_wxyz(b[i].q_WS);
    max_dR = std::max(max_dR, qa.angularDistance(qb));
  }
  std::printf("[figures] free flight %.1f s, travel %.3f m: max |p_mujoco - p_rigid| = %.3f mm, attitude %.4f deg; "
              "saturated %llu\n", a.back().t, travel, max_dp * 1e3, max_dR * 180 / M_PI,
              static_cast<unsigned long long>(mujoco(*mj).counters().allocation_saturated));
  EXPECT_GT(travel, 0.05);  // the vehicle did fly
  EXPECT_LT(max_dp, 1e-3);
  EXPECT_EQ(mujoco(*mj).counters().allocation_saturated, 0u);
  EXPECT_EQ(mujoco(*mj).counters().sim_faults, 0u);
}

// Rung 1, contact: the wall the tip's slide joint calibrates (2000 N/m, 30 N s/m, mu 0.4)
// against the analytic wall with the same k, c and mu and no viscous friction: steady push
// force and the sliding friction ratio within 2 % (the issue's tolerances).
TEST(MujocoLadder, ContactForceAndFrictionWithin2PercentOfTheAnalyticWall) {
  const auto wall = write_structure("wall", "<geom type=\"plane\" pos=\"0.7 0 1.5\" zaxis=\"-1 0 0\" size=\"1 1 0.01\" friction=\"0.4 0 0\"/>");
  const std::vector<Layer> station{kPushSlide, kPerfectOperator, kTranslationOnly};
  const auto mj = run(station, with(mujoco_on(wall), {kRealismOff}));
  const auto rb = run(station, {rigid_body("wall: {normal_W: [-1, 0, 0], point_W: [0.7, 0, 0], stiffness_N_per_m: 2000,"
                                           " damping_Ns_per_m: 30, mu_coulomb: 0.4, viscous_Ns_per_m: 0}, ")});
  const auto fx = [](const LockstepSample& s) { return s.wrench_ext_S[0]; };
  const auto fz = [](const LockstepSample& s) { return std::abs(s.wrench_ext_S[2]); };
  const auto in_contact = [](const LockstepSample& s) { return s.in_contact ? 1.0 : 0.0; };
  const double f_mj = mean_over(mj->trace(), 17.0, 19.5, fx), f_rb = mean_over(rb->trace(), 17.0, 19.5, fx);
  std::printf("[figures] steady push: mujoco %.4f N, rigid body %.4f N\n", f_mj, f_rb);
  EXPECT_LT(f_rb, -5.0);
  EXPECT_NEAR(f_mj, f_rb, 0.02 * std::abs(f_rb));
  // Under rate control the steady force is the operator's push on either plant; the wall's
  // stiffness shows in how deep the tip goes: the CoM's x within 2 % of f / k (5 mm at 10 N).
  const auto px = [](const LockstepSample& s) { return s.p_WS[0]; };
  const double x_mj = mean_over(mj->trace(), 17.0, 19.5, px), x_rb = mean_over(rb->trace(), 17.0, 19.5, px);
  std::printf("[figures] steady push depth: mujoco x %.5f m, rigid body x %.5f m (f / k = %.2f mm)\n", x_mj, x_rb,
              std::abs(f_rb) / 2000 * 1e3);
  EXPECT_NEAR(x_mj, x_rb, 0.02 * std::abs(f_rb) / 2000.0);
  EXPECT_EQ(mean_over(mj->trace(), 17.0, 19.5, in_contact), 1.0);
  for (const auto& [t0, t1] : {std::pair{21.5, 25.0}, std::pair{26.5, 30.0}}) {
    const double r_mj = mean_over(mj->trace(), t0, t1, fz) / std::abs(mean_over(mj->trace(), t0, t1, fx));
    const double r_rb = mean_over(rb->trace(), t0, t1, fz) / std::abs(mean_over(rb->trace(), t0, t1, fx));
    // Sliding, the contact is continuous as on the analytic wall (with MuJoCo's own friction
    // it was absent one step in four, docs/mujoco.md).
    const double c_mj = mean_over(mj->trace(), t0, t1, in_contact), c_rb = mean_over(rb->trace(), t0, t1, in_contact);
    std::printf("[figures] sliding %.1f-%.1f s: contact fraction mujoco %.3f, rigid body %.3f\n", t0, t1, c_mj, c_rb);
    EXPECT_EQ(c_mj, 1.0);
    const double vz = mean_over(mj->trace(), t0, t1, [](const LockstepSample& s) { return s.v_W[2]; });
    std::printf("[figures] sliding %.1f-%.1f s (v_z %.3f m/s): |f_z / f_x| mujoco %.4f, rigid body %.4f\n", t0, t1, vz,
                r_mj, r_rb);
    EXPECT_GT(std::abs(vz), 0.005);  // it does slide
    EXPECT_NEAR(r_mj, r_rb, 0.02 * r_rb);
  }
}

// Realism on (lag, slew, estimator, noise, the shipped overlay): the same seed gives a
// bit-identical trace, a different seed a different one (the noise is in the loop).
TEST(MujocoLadder, SameSeedGivesABitIdenticalTrace) {
  const auto wall = write_structure("wall_det", "<geom type=\"plane\" pos=\"0.7 0 1.5\" zaxis=\"-1 0 0\" size=\"1 1 0.01\" friction=\"0.4 0 0\"/>");
  const Layer push{"push.yaml", R"(
haptic:
  simulated:
    scenario:
      name: ladder_determinism
      duration_s: 8
      intents:
        - {start_s: 1, end_s: 5, kind: push, axis: 0, value: 10, ramp_s: 0.5}
        - {start_s: 5, end_s: 8, kind: push, direction: [1, 0, 1, 0, 0, 0], value: 10, ramp_s: 0.3}
)"};
  const std::vector<Layer> station{push, kPerfectOperator, kTranslationOnly};
  const Layer other_seed{"seed.yaml", "platform: {mujoco: {seed: 3}}\n"};
  std::ostringstream a, b, c;
  run(station, mujoco_on(wall))->write_csv(a);
  run(station, mujoco_on(wall))->write_csv(b);
  run(station, with(mujoco_on(wall), {other_seed}))->write_csv(c);
  EXPECT_GT(a.str().size(), 100000u);  // ~9 s of 1 kHz rows
  EXPECT_TRUE(a.str() == b.str());
  EXPECT_FALSE(a.str() == c.str());
}

// A non-planar structure with the realism on: pushing onto a pipe (radius 0.1 m, axis along
// y) 2 cm above its axis, the contact normal is tilted 11.5 deg; friction (mu 0.3 > tan 11.5
// deg = 0.2) holds the tip on the curved surface: steady contact, the push's force, no fault.
TEST(MujocoLadder, PipeIsContactedAndHeldStably) {
  const auto pipe = write_structure("pipe", "<geom type=\"cylinder\" pos=\"0.8 0 1.48\" zaxis=\"0 1 0\" size=\"0.1 1\" friction=\"0.3 0 0\"/>");
  const Layer push{"push.yaml", R"(
haptic:
  simulated:
    scenario:
      name: ladder_pipe
      duration_s: 14
      intents:
        - {start_s: 1, end_s: 14, kind: push, axis: 0, value: 8, ramp_s: 0.5}
)"};
  const auto r = run({push, kPerfectOperator, kTranslationOnly}, mujoco_on(pipe));
  const auto& tr = r->trace();
  const auto in_contact = [](const LockstepSample& s) { return s.in_contact ? 1.0 : 0.0; };
  const auto fn = [](const LockstepSample& s) { return Eigen::Vector3d(s.wrench_ext_S.data()).norm(); };
  const auto z = [](const LockstepSample& s) { return s.p_WS[2]; };
  const double contact = mean_over(tr, 9.0, 13.0, in_contact), f = mean_over(tr, 9.0, 13.0, fn);
  const double drift = mean_over(tr, 12.0, 13.0, z) - mean_over(tr, 9.0, 10.0, z);
  const VehicleSummary v = r->vehicle_summary();
  std::printf("[figures] pipe: contact fraction %.3f, |f| %.2f N, z drift %.2f mm over 3 s, max pitch %.2f deg, "
              "sim faults %llu\n", contact, f, drift * 1e3, v.max_pitch_in_contact_deg,
              static_cast<unsigned long long>(mujoco(*r).counters().sim_faults));
  EXPECT_GT(contact, 0.95);
  EXPECT_NEAR(f, 8.0, 0.8);  // the operator's push, as on a flat wall (10 %: the slope's share)
  EXPECT_LT(std::abs(drift), 0.005);  // held, not sliding off the crest
  EXPECT_EQ(mujoco(*r).counters().sim_faults, 0u);
  EXPECT_EQ(v.platform_faults, 0u);
}

}  // namespace
}  // namespace teleop::service
