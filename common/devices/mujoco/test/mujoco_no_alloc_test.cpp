// The MuJoCo platform's read() and write() (allocation, servo slew, MuJoCo step, estimator,
// pose measurements, F/T) touch no C++ heap, in contact and with every realism part on.

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <filesystem>

#include "devices/mujoco/mujoco_vehicle.hpp"
#include "testing/alloc_guard.hpp"

namespace teleop::devices {
namespace {

TEST(NoAllocation, MujocoPlatformReadWrite) {
  const char* src = std::getenv("TELEOP_SOURCE_DIR");
  MujocoVehicleConfig c;
  c.vehicle_model = std::string(src ? src : TELEOP_MUJOCO_TEST_SOURCE_DIR) + "/deploy/mujoco/omav.xml";
  c.structure = (std::filesystem::temp_directory_path() / "teleop_mujoco_noalloc_wall.xml").string();
  // The tip 1 mm from a wall: pushed, it touches.
  std::ofstream(c.structure) << "<mujoco><worldbody><geom type=\"plane\" pos=\"0.601 0 1.5\" zaxis=\"-1 0 0\""
                                " size=\"1 1 0.01\" friction=\"0.4 0 0\"/></worldbody></mujoco>\n";
  c.start.p = math::Vec3(0, 0, 1.5);
  MujocoVehicle v(c);
  PlatformCommand cmd;
  cmd.u_S << 5, 0, 0, 0, 0, 0;  // push along x_S
  bool touched = false;
  testing::AllocationGuard guard;
  for (int i = 0; i < 2000; ++i) {
    const PlatformReading r = v.read(0.001 * i);
    touched = touched || r.in_contact;
    cmd.u_S[2] = i % 200 < 100 ? 2.0 : -2.0;  // and up and down: tilts, slew limit
    v.write(0.001 * i, cmd);
  }
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_TRUE(touched);
  EXPECT_GT(v.counters().pose_updates, 150u);
}

}  // namespace
}  // namespace teleop::devices
