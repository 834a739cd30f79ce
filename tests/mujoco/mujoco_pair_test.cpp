// Push-and-slide on the MuJoCo vehicle, station and vehicle as two processes over real DDS:
// the vehicle arms, reaches the whiteboard, and the friction at the tip pitches the measured
// contact torque about y_S positive while sliding up and negative while sliding down (the
// paper's Fig. 6 sign change), read from the vehicle's recorded log and typed summary.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "harness.hpp"
#include "log/foxglove.hpp"
#include "summary.hpp"

namespace teleop::integration {
namespace {

using namespace std::chrono_literals;
using log::signals::ModeSignal;
using log::signals::Pose;
using log::signals::Wrench;

double figure(const devices::DeviceReport& r, const std::string& name) {
  for (const auto& [k, v] : r.figures)
    if (k == name) return v;
  ADD_FAILURE() << "no figure " << name << " in the platform report";
  return NAN;
}

// The shipped overlay with absolute model paths (the tests run in the build tree), written
// into `dir`; `structure` replaces the whiteboard when given.
std::string mujoco_overlay(const std::string& dir, const std::string& vehicle_model = "",
                           const std::string& structure = "") {
  std::string text = read_text(testing::source_path("deploy/config/vehicle_mujoco.yaml"));
  text = replace_once(text, "vehicle_model: deploy/mujoco/omav.xml",
                      "vehicle_model: " + (vehicle_model.empty() ? testing::source_path("deploy/mujoco/omav.xml") : vehicle_model));
  text = replace_once(text, "structure: deploy/mujoco/whiteboard.xml",
                      "structure: " + (structure.empty() ? testing::source_path("deploy/mujoco/whiteboard.xml") : structure));
  const std::string path = dir + "/vehicle_mujoco.yaml";
  write_text(path, text);
  return path;
}

// A bad model stops teleop-vehicle with exit code 2 before anything starts, naming the file
// and MuJoCo's own message, or the name the backend needs.
TEST(MujocoBadModel, ExitsWithCode2NamingIt) {
  const TestDir dir("mujoco-bad");
  const std::string malformed = dir + "/malformed.xml";
  write_text(malformed, "<mujoco><worldbody><geom type=\"box\" size=\"1\"</worldbody>\n");
  const std::string incomplete = dir + "/incomplete.xml";
  write_text(incomplete, replace_once(read_text(testing::source_path("deploy/mujoco/omav.xml")),
                                      "<general name=\"thrust3l\" site=\"rotor3l\" class=\"rotor\" gear=\"0 0 1 0 0 0.005\"/>", ""));
  struct Case {
    std::string vehicle_model, structure, must_name;
  };
  for (const Case& c : {Case{"", malformed, "structure '" + malformed + "': MuJoCo: XML parse error"},
                        Case{incomplete, "", "vehicle_model '" + incomplete + "' has no actuator 'thrust3l'"},
                        Case{"", dir.path() + "/missing.xml", "structure '" + dir.path() + "/missing.xml': no such file"}}) {
    ServiceRun run;
    run.domain = 96;  // never reached: the config is rejected before any DDS entity exists
    run.overlays = {mujoco_overlay(dir, c.vehicle_model, c.structure)};
    run.duration_s = 2;  // if it wrongly starts, it ends by itself
    run.output = dir + "/out.txt";
    auto proc = start(Service::kVehicle, run);
    const int rc = proc->wait(10s);
    const std::string out = proc->output();
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find(c.must_name), std::string::npos) << "message does not name '" << c.must_name << "':\n" << out;
  }
}

// On the MuJoCo vehicle (the overlay), or on the deployed analytic one (its whiteboard world
// is the same board: 0.4 m ahead of the tip, mu 0.3).
void push_and_slide(bool on_mujoco) {
  const TestDir dir("mujoco-pair");
  const std::string scenario = testing::source_path("tests/mujoco/scenarios/push_slide.yaml");
  ServiceRun vehicle_run = service_run("cyclonedds", 97, scenario, 60, dir, "vehicle");
  const ServiceRun station_run = service_run("cyclonedds", 97, scenario, 0, dir, "station");
  if (on_mujoco) vehicle_run.overlays = {mujoco_overlay(dir)};
  else vehicle_run.world = testing::source_path("deploy/worlds/whiteboard.yaml");

  auto vehicle = start(Service::kVehicle, vehicle_run);
  auto station = start(Service::kStation, station_run);
  // The scenario is 22 s; the station exits 1 s after it. 45 s bounds a loaded machine.
  const int station_rc = station->wait(45s);
  const int vehicle_rc = vehicle->stop();
  ASSERT_EQ(station_rc, 0) << station->output();
  ASSERT_EQ(vehicle_rc, 0) << vehicle->output();
  const service::VehicleSummary summary = service::read_vehicle_summary(vehicle_run.summary);
  EXPECT_EQ(summary.platform.backend, on_mujoco ? "mujoco" : "simulated");
  if (on_mujoco) {
    EXPECT_EQ(figure(summary.platform, "sim_faults"), 0.0);
    EXPECT_GT(figure(summary.platform, "pose_updates"), 1000.0);  // the estimator was in the loop
  }

  Recording log(vehicle_run.log);
  const auto& mode = log.channel<ModeSignal>("vehicle/mode");
  const auto& contact = log.channel<Wrench>("vehicle/wrench_ext_S");
  const auto& pose = log.channel<Pose>("vehicle/pose_W");
  const auto* rotor = on_mujoco ? &log.channel<log::foxglove::SceneUpdate>("vehicle/scene/rotor3") : nullptr;
  const auto& structure = log.channel<log::foxglove::SceneUpdate>("vehicle/scene/structure");
  log.read();
  // The 3D view draws the structure (latched: once per session): the whiteboard, as its MJCF box on MuJoCo
  // (whiteboard.xml: half sizes 0.01 1.0 0.8 at [1.01, 0, 1.5]), as the analytic world's plane
  // (unbounded: a 2 m x 2 m x 2 cm cube) otherwise. 1e-12: the MJCF values through a doubling.
  ASSERT_EQ(structure.size(), 1u);  // one shape, recorded once
  const auto& board = structure.front().value.entities.items[0];
  EXPECT_EQ(board.id.view(), "structure0");
  EXPECT_EQ(board.frame_id.view(), "W");
  ASSERT_EQ(board.cubes.size, 1u);
  const auto& cube = board.cubes.items[0];
  if (on_mujoco) {
    EXPECT_NEAR(cube.pose.position.x, 1.01, 1e-12);
    EXPECT_NEAR(cube.size.y, 2.0, 1e-12);
    EXPECT_NEAR(cube.size.z, 1.6, 1e-12);
  } else {
    EXPECT_EQ(cube.size.x, 0.02);
    EXPECT_EQ(cube.size.y, 2.0);
  }
  // The 3D view draws the arms' thrusts (10 Hz): about a sixth of the weight each, in hover.
  if (rotor) {
    ASSERT_GT(rotor->size(), 150u);  // > 15 s of the ~25 s run
    const double shaft_m = rotor->front().value.entities.items[0].arrows.items[0].shaft_length;
    EXPECT_NEAR(shaft_m, 0.01 * 4.5 * 9.81 / 6, 0.01 * 1.0) << "0.01 m/N; within 1 N of hover";
  }
  const std::int64_t t_arm = first_track_ns(mode);
  ASSERT_GE(t_arm, 0) << vehicle->output();
  const auto at = [&](double s) { return t_arm + static_cast<std::int64_t>(s * 1e9); };
  const auto tau_y = [](const Wrench& w) { return w.wrench[4]; };
  const auto f_x = [](const Wrench& w) { return w.wrench[0]; };
  const double push = mean_over<Wrench>(contact, at(9.0), at(11.8), f_x);
  const double up = mean_over<Wrench>(contact, at(12.5), at(15.5), tau_y);
  const double down = mean_over<Wrench>(contact, at(17.5), at(19.5), tau_y);
  const auto z = [](const Pose& p) { return p.p[2]; };
  const double z_up = mean_over<Pose>(pose, at(15.0), at(15.5), z) - mean_over<Pose>(pose, at(12.5), at(13.0), z);
  const double z_down = mean_over<Pose>(pose, at(19.0), at(19.5), z) - mean_over<Pose>(pose, at(16.5), at(17.0), z);
  std::printf("[figures] %s pair: push f_x %.2f N; slide up dz %.3f m tau_y %.3f N m; down dz %.3f m tau_y %.3f N m; "
              "max pitch in contact %.2f deg\n", on_mujoco ? "mujoco" : "analytic", push, z_up, up, z_down, down,
              summary.max_pitch_in_contact_deg);
  if (on_mujoco)
    std::printf("[figures] mujoco pair: saturated %.0f, slew limited %.0f\n", figure(summary.platform, "allocation_saturated"),
                figure(summary.platform, "servo_slew_limited"));
  EXPECT_LT(push, -3.0);  // pressing on the board (the wall pushes back along -x_S)
  EXPECT_GT(z_up, 0.02);
  EXPECT_LT(z_down, -0.02);
  // mu 0.3 at ~6 N on a 0.6 m lever: ~1 N m; the sign is the claim. Margin 0.1 N m: 20 x the
  // F/T torque noise (0.005 N m per sample, averaged here over ~2000 samples).
  EXPECT_GT(up, 0.1);
  EXPECT_LT(down, -0.1);
}

TEST(MujocoPair, PushAndSlideFlipsTheFrictionTorque) { push_and_slide(true); }

// The same pair on the analytic plant, for the figures beside (not in CI: `mujoco_pair_test
// --gtest_filter=AnalyticPair.*`, docs/mujoco.md).
TEST(AnalyticPair, PushAndSlideFlipsTheFrictionTorque) { push_and_slide(false); }

}  // namespace
}  // namespace teleop::integration
