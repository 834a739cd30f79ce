# The MuJoCo vehicle in two processes over real DDS: teleop-station + teleop-vehicle with
# deploy/config/vehicle_mujoco.yaml, push-and-slide. ~25 s; RUN_SERIAL like the other pairs.
add_executable(mujoco_pair_test mujoco_pair_test.cpp)
target_link_libraries(mujoco_pair_test PRIVATE teleop_integration_harness GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_options(mujoco_pair_test PRIVATE ${TELEOP_WARNINGS})
add_dependencies(mujoco_pair_test teleop-station teleop-vehicle)
teleop_add_gtest_case(mujoco_pair_push_and_slide mujoco_pair_test FILTER MujocoPair.* LABELS integration TIMEOUT 120 RUN_SERIAL)
# ~1 s: bad models exit 2 naming the file and MuJoCo's message, or the missing name.
teleop_add_gtest_case(mujoco_bad_model mujoco_pair_test FILTER MujocoBadModel.* LABELS integration TIMEOUT 60)
# <1 s: the station binary links no MuJoCo, the vehicle binary no libspnav.
add_test(NAME mujoco_link_sides COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/link_sides_test.sh
         $<TARGET_FILE:teleop-station> $<TARGET_FILE:teleop-vehicle>)
set_tests_properties(mujoco_link_sides PROPERTIES LABELS unit TIMEOUT 30)
# A separate command (~1-2 min), not a test: the stability sweep on the MuJoCo vehicle.
add_executable(mujoco_stability_sweep mujoco_stability_sweep.cpp)
target_link_libraries(mujoco_stability_sweep PRIVATE teleop_stability_suite)
target_compile_options(mujoco_stability_sweep PRIVATE ${TELEOP_WARNINGS})
target_compile_definitions(mujoco_stability_sweep PRIVATE TELEOP_MUJOCO_SWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
