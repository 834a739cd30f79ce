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
# Separate commands, not tests: the stability sweep on the MuJoCo vehicle (the suite's
# run_point and criteria with the MuJoCo plant, mujoco_plant.hpp), in lockstep (~1 min) and
# over DDS (two processes per point, ~13 min; docs/mujoco.md). The DDS grid and the
# identification walk are not built by default (CI does not run them):
#   cmake --build build --target mujoco_stability_dds_sweep mujoco_identification_walk
add_library(teleop_mujoco_plant STATIC mujoco_plant.cpp)
target_link_libraries(teleop_mujoco_plant PUBLIC teleop_stability_suite)
target_include_directories(teleop_mujoco_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(teleop_mujoco_plant PRIVATE ${TELEOP_WARNINGS})
add_executable(mujoco_stability_sweep mujoco_stability_sweep.cpp)
target_link_libraries(mujoco_stability_sweep PRIVATE teleop_mujoco_plant)
target_compile_options(mujoco_stability_sweep PRIVATE ${TELEOP_WARNINGS})
add_executable(mujoco_stability_dds_sweep EXCLUDE_FROM_ALL mujoco_stability_dds_sweep.cpp)
target_link_libraries(mujoco_stability_dds_sweep PRIVATE teleop_mujoco_plant teleop_stability_dds Threads::Threads)
target_compile_options(mujoco_stability_dds_sweep PRIVATE ${TELEOP_WARNINGS})
add_dependencies(mujoco_stability_dds_sweep teleop-station teleop-vehicle)
# A separate command, not a test (~6 min): the identification scenario on the MuJoCo vehicle
# in lockstep, one realism part off per row, each fitted by teleop-identify (docs/mujoco.md).
add_executable(mujoco_identification_walk EXCLUDE_FROM_ALL mujoco_identification_walk.cpp)
target_link_libraries(mujoco_identification_walk PRIVATE teleop::node teleop::mujoco_platform teleop_identify_tool)
target_compile_options(mujoco_identification_walk PRIVATE ${TELEOP_WARNINGS})
