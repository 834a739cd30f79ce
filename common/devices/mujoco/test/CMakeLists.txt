teleop_add_gtest(mujoco_vehicle_test SOURCES mujoco_vehicle_test.cpp LIBS teleop::mujoco_platform LABELS unit TIMEOUT 60)
target_compile_definitions(mujoco_vehicle_test PRIVATE TELEOP_MUJOCO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
