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
