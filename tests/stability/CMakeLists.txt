# Stability suite (lockstep, deterministic): round-trip delay sweep of push-and-slide against
# a stiff wall with and without the passivity stabilizer. The library holds the per-point
# metrics; stability_sweep prints the table/CSV; plot_stability.py draws the figure.
add_library(teleop_stability_suite STATIC stability_suite.cpp)
target_link_libraries(teleop_stability_suite PUBLIC teleop::node)
target_include_directories(teleop_stability_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(teleop_stability_suite PRIVATE
  TELEOP_STABILITY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(teleop_stability_suite PRIVATE ${TELEOP_WARNINGS})

add_executable(stability_sweep stability_sweep.cpp)
target_link_libraries(stability_sweep PRIVATE teleop_stability_suite)
target_compile_options(stability_sweep PRIVATE ${TELEOP_WARNINGS})

teleop_add_gtest(stability_test SOURCES stability_test.cpp LIBS teleop_stability_suite
                 LABELS stability TIMEOUT 120)
teleop_add_benchmark(stability_sweep_bench SOURCES stability_sweep_bench.cpp
                     LIBS teleop_stability_suite)

# Points over real DDS (two processes, the services' impairment layer; dds_point.hpp). In CI
# three of them: 25 kN/m, 10 % loss, 0 / 1 / 2 s round trip, ~23 s each; RUN_SERIAL like the
# other timing-sensitive pair runs (a loop descheduled for > 100 ms holds the vehicle and
# restarts the transient). The whole grid is a separate command, stability_dds_sweep (on the
# MuJoCo vehicle: tests/mujoco, mujoco_stability_dds_sweep).
add_library(teleop_stability_dds STATIC dds_point.cpp dds_sweep.cpp)
target_link_libraries(teleop_stability_dds PUBLIC teleop_stability_suite teleop_integration_harness)
target_compile_options(teleop_stability_dds PRIVATE ${TELEOP_WARNINGS})

add_executable(stability_dds_test stability_dds_test.cpp)
target_link_libraries(stability_dds_test PRIVATE teleop_stability_dds GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_options(stability_dds_test PRIVATE ${TELEOP_WARNINGS})
add_dependencies(stability_dds_test teleop-station teleop-vehicle)
foreach(point rtt0 rtt1000 rtt2000)
  teleop_add_gtest_case(stability_dds_${point} stability_dds_test FILTER Points/OverDds.*/${point}
                        LABELS stability TIMEOUT 150 RUN_SERIAL)
endforeach()

add_executable(stability_dds_sweep stability_dds_sweep.cpp)
target_link_libraries(stability_dds_sweep PRIVATE teleop_stability_dds Threads::Threads)
target_compile_options(stability_dds_sweep PRIVATE ${TELEOP_WARNINGS})
add_dependencies(stability_dds_sweep teleop-station teleop-vehicle)
