# The MuJoCo vehicle backend (Debian libmujoco-dev 2.2.2). Only this target links MuJoCo.
# Debian's mujocoConfig.cmake names /usr/include/libqhull_r/, which libmujoco-dev does not
# pull in, so the library and header are found directly.
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
teleop_add_library(mujoco_platform
  SOURCES mujoco_vehicle.cpp
  PUBLIC_DEPS teleop::devices teleop::vehicle teleop::config
  PRIVATE_DEPS ${MUJOCO_LIBRARY})
target_include_directories(teleop_mujoco_platform PRIVATE ${MUJOCO_INCLUDE_DIR})
# The registry (teleop::devices, platform_registry.cpp) lists this backend: a cycle between static
# libraries, which CMake links as such.
target_link_libraries(teleop_devices PRIVATE teleop_mujoco_platform)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
