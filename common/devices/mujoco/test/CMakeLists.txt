teleop_add_gtest(mujoco_vehicle_test SOURCES mujoco_vehicle_test.cpp LIBS teleop::mujoco_platform LABELS unit TIMEOUT 60)
target_compile_definitions(mujoco_vehicle_test PRIVATE TELEOP_MUJOCO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# read()/write() run in the 1 kHz thread: no C++ heap (the guard counts operator new; MuJoCo's
# own buffers live in mjData, allocated at construction).
teleop_add_gtest(mujoco_no_alloc_test SOURCES mujoco_no_alloc_test.cpp
                 LIBS teleop::mujoco_platform teleop::alloc_guard LABELS unit TIMEOUT 60)
target_compile_definitions(mujoco_no_alloc_test PRIVATE TELEOP_MUJOCO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
