// The `mujoco` platform backend on its own: bad models are refused naming the file and
// MuJoCo's message or the missing name, the F/T reading is the wall's wrench with the tool's
// weight removed, and a non-finite state is a counted platform fault.

#include "devices/mujoco/mujoco_vehicle.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace teleop::devices {
namespace {

std::string source_dir() {
  const char* s = std::getenv("TELEOP_SOURCE_DIR");
  return s ? s : TELEOP_MUJOCO_TEST_SOURCE_DIR;
}
std::string omav() { return source_dir() + "/deploy/mujoco/omav.xml"; }

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("teleop_mujoco_test_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

MujocoVehicleConfig config(const std::string& structure) {
  MujocoVehicleConfig c;
  c.vehicle_model = omav();
  c.structure = structure;
  c.start.p = math::Vec3(0, 0, 1.5);
  return c;
}

std::string error_of(const MujocoVehicleConfig& c) {
  try {
    MujocoVehicle v(c);
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "";
}

const char* kEmpty = "<mujoco><worldbody/></mujoco>\n";

TEST(MujocoVehicleBadInput, MissingFileIsNamed) {
  const std::string e = error_of(config("/nonexistent/structure.xml"));
  EXPECT_NE(e.find("structure '/nonexistent/structure.xml': no such file"), std::string::npos) << e;
}

TEST(MujocoVehicleBadInput, MalformedFileIsNamedWithMujocosError) {
  const std::string bad = temp_file("malformed.xml", "<mujoco><worldbody><geom type=\"box\" size=\"1\"</worldbody>\n");
  const std::string e = error_of(config(bad));
  EXPECT_NE(e.find("structure '" + bad + "': MuJoCo: "), std::string::npos) << e;
  EXPECT_NE(e.find("XML"), std::string::npos) << e;  // MuJoCo's own message (an XML parse error)
}

TEST(MujocoVehicleBadInput, AModelWithoutANeededNameIsRefusedNamingIt) {
  const std::string structure = temp_file("empty.xml", kEmpty);
  struct Case {
    std::string remove, name;
  };
  for (const Case& c : {Case{"<general name=\"thrust3l\" site=\"rotor3l\" class=\"rotor\" gear=\"0 0 1 0 0 0.005\"/>",
                             "actuator 'thrust3l'"},
                        Case{"<force name=\"ft_force\" site=\"ft\"/>", "sensor 'ft_force'"},
                        Case{"<site name=\"tip\" pos=\"0.02 0 0\"/>", "site 'tip'"}}) {
    std::string text = read(omav());
    const auto at = text.find(c.remove);
    ASSERT_NE(at, std::string::npos) << c.remove;
    text.erase(at, c.remove.size());
    MujocoVehicleConfig cfg = config(structure);
    cfg.vehicle_model = temp_file("incomplete.xml", text);
    const std::string e = error_of(cfg);
    EXPECT_NE(e.find("vehicle_model '" + cfg.vehicle_model + "' has no " + c.name), std::string::npos) << e;
  }
}

// At rest in hover the F/T sensor carries the rod's weight; the reading removes it.
TEST(MujocoVehicle, FtReadingRemovesTheToolWeight) {
  MujocoVehicleConfig c = config(temp_file("empty.xml", kEmpty));
  c.ft_noise_force_N = c.ft_noise_torque_Nm = 0.0;
  c.estimator = false;
  MujocoVehicle v(c);
  PlatformCommand hold;
  for (int i = 0; i <= 200; ++i) {
    v.read(0.001 * i);
    v.write(0.001 * i, hold);
  }
  const PlatformReading r = v.read(0.2);
  // Left: the tool's inertial reaction to 0.2 s of open-loop drift (|a| well below 0.1 m/s^2).
  EXPECT_LT(r.wrench_ext_S.head<3>().norm(), 0.02) << r.wrench_ext_S.transpose();
  EXPECT_LT(r.wrench_ext_S.tail<3>().norm(), 0.01) << r.wrench_ext_S.transpose();
  EXPECT_FALSE(r.in_contact);
  EXPECT_TRUE(r.ok);
}

// What the viewer draws: in hover the six arms at 0.30 m carry the weight, thrust along z_S.
TEST(MujocoVehicle, ActuatorsCarryTheWeightInHover) {
  MujocoVehicle v(config(temp_file("empty.xml", kEmpty)));
  const auto a = v.actuators();
  ASSERT_TRUE(a.has_value());
  ASSERT_EQ(a->arms, 6);
  math::Vec3 total = math::Vec3::Zero();
  for (int k = 0; k < a->arms; ++k) {
    EXPECT_NEAR(a->p_S[k].head<2>().norm(), 0.30, 1e-6);  // omav.xml gives 6 decimals
    total += a->thrust_S[k];
  }
  // The lag states are preset to the hover thrust at the start (4.5 kg x 9.81 m/s^2).
  EXPECT_LT((total - math::Vec3(0, 0, v.mass_kg() * 9.81)).norm(), 1e-6) << total.transpose();
}

// A non-finite command diverges the simulation: the next reading is not ok, counted, and the
// simulation restarts from the start pose.
TEST(MujocoVehicle, NonFiniteStateIsACountedPlatformFault) {
  MujocoVehicle v(config(temp_file("empty.xml", kEmpty)));
  PlatformCommand bad;
  bad.u_S.setConstant(std::nan(""));
  v.read(0.0);
  v.write(0.0, bad);
  v.read(0.001);
  v.write(0.001, bad);
  const PlatformReading r = v.read(0.002);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(v.counters().sim_faults, 1u);
  EXPECT_EQ(v.report().faults, 1u);
  EXPECT_TRUE(v.true_pose().p.allFinite());
  EXPECT_TRUE(v.read(0.003).ok);  // the fault is one reading, not a latch
}

// What the viewer draws of the structure: the shipped models' geoms with their poses in W and
// full sizes (MJCF gives half sizes), none of the vehicle's own geoms. Tolerance 1e-9: the
// MJCF values through MuJoCo's frame conversion (zaxis -> quaternion -> matrix), a few ulp.
TEST(MujocoVehicleScene, ShippedStructuresAreDescribedAsShapesInW) {
  using Kind = WorldShape::Kind;
  const auto structure = [](const std::string& file) {
    return MujocoVehicle(config(source_dir() + "/deploy/mujoco/" + file)).scene()->structure;
  };
  const auto pipe = structure("pipe.xml");  // cylinder r 0.1, half length 1.0, at [1.1, 0, 1.5], axis y_W
  ASSERT_EQ(pipe.size(), 1u);
  EXPECT_EQ(pipe[0].kind, Kind::kCylinder);
  EXPECT_LT((pipe[0].X_WG.p - math::Vec3(1.1, 0, 1.5)).norm(), 1e-9);
  EXPECT_LT((pipe[0].X_WG.R.col(2) - math::Vec3::UnitY()).norm(), 1e-9);
  EXPECT_LT((pipe[0].size_m - math::Vec3(0.2, 0.2, 2.0)).norm(), 1e-9);
  EXPECT_EQ(pipe[0].rgba, (std::array<double, 4>{0.7f, 0.7f, 0.75f, 1.0f}));  // MuJoCo stores float
  const auto board = structure("whiteboard.xml");  // box half sizes 0.01 1.0 0.8 at [1.01, 0, 1.5]
  ASSERT_EQ(board.size(), 1u);
  EXPECT_EQ(board[0].kind, Kind::kBox);
  EXPECT_LT((board[0].X_WG.p - math::Vec3(1.01, 0, 1.5)).norm(), 1e-9);
  EXPECT_LT((board[0].X_WG.R - math::Mat3::Identity()).norm(), 1e-9);
  EXPECT_LT((board[0].size_m - math::Vec3(0.02, 2.0, 1.6)).norm(), 1e-9);
  EXPECT_TRUE(structure("free_flight.xml").empty());
}

// A user's structure: each primitive kind, a body of its own, and a mesh (not a primitive: left out).
TEST(MujocoVehicleScene, EveryPrimitiveKindOfAUserStructureIsDescribed) {
  using Kind = WorldShape::Kind;
  const std::string path = temp_file("kinds.xml", R"(<mujoco><asset>
    <mesh name="tet" vertex="0 0 0 1 0 0 0 1 0 0 0 1"/></asset><worldbody>
    <geom type="plane" pos="0 0 0.1" size="3 4 0.1"/>
    <geom type="sphere" pos="2 0 1" size="0.05"/>
    <geom type="capsule" pos="2 1 1" size="0.03 0.2"/>
    <geom type="ellipsoid" pos="2 2 1" size="0.1 0.2 0.3"/>
    <geom type="mesh" mesh="tet" pos="5 5 5"/>
    <body pos="3 0 1"><geom type="box" pos="0 0 0.5" size="0.1 0.1 0.1"/></body>
  </worldbody></mujoco>
)");
  const auto shapes = MujocoVehicle(config(path)).scene()->structure;
  ASSERT_EQ(shapes.size(), 5u);
  EXPECT_EQ(shapes[0].kind, Kind::kPlane);
  EXPECT_LT((shapes[0].size_m - math::Vec3(6, 8, 0)).norm(), 1e-12);
  EXPECT_LT((shapes[0].X_WG.R.col(2) - math::Vec3::UnitZ()).norm(), 1e-12);  // the plane's normal
  EXPECT_EQ(shapes[1].kind, Kind::kSphere);
  EXPECT_LT((shapes[1].size_m - math::Vec3::Constant(0.1)).norm(), 1e-12);
  EXPECT_EQ(shapes[2].kind, Kind::kCapsule);
  EXPECT_LT((shapes[2].size_m - math::Vec3(0.06, 0.06, 0.4)).norm(), 1e-12);
  EXPECT_EQ(shapes[3].kind, Kind::kSphere);  // an ellipsoid: the sphere's three diameters
  EXPECT_LT((shapes[3].size_m - math::Vec3(0.2, 0.4, 0.6)).norm(), 1e-12);
  EXPECT_EQ(shapes[4].kind, Kind::kBox);
  EXPECT_LT((shapes[4].X_WG.p - math::Vec3(3, 0, 1.5)).norm(), 1e-12);  // the body's pose composed
}

}  // namespace
}  // namespace teleop::devices
