# Cost and scale (docs/cost.md): N pairs of real services on one domain (or across two
# network namespaces), CPU per thread, RTT, overruns; an overload with a CPU hog.
add_library(teleop_scale_pairs STATIC pairs.cpp)
target_include_directories(teleop_scale_pairs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_scale_pairs PUBLIC teleop_integration_harness teleop::node)
target_compile_options(teleop_scale_pairs PRIVATE ${TELEOP_WARNINGS})

# The benchmark (never a ctest entry): build/tests/scale/scale_bench --pairs 16 ...
teleop_add_benchmark(scale_bench SOURCES scale_bench.cpp LIBS teleop_scale_pairs)
if(TARGET scale_bench)
  target_compile_definitions(scale_bench PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 TELEOP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(scale_bench teleop-station teleop-vehicle)
endif()

add_executable(scale_test scale_test.cpp)
target_link_libraries(scale_test PRIVATE teleop_scale_pairs GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_options(scale_test PRIVATE ${TELEOP_WARNINGS})
add_dependencies(scale_test teleop-station teleop-vehicle)
# ~27 s: four pairs (8 processes) on one Cyclone domain, push_short.
teleop_add_gtest_case(scale_four_pairs scale_test FILTER FourPairs.* LABELS "scale;integration" TIMEOUT 120 RUN_SERIAL)
# ~27 s: one pair, a SCHED_FIFO hog on both cores for 2 s in contact (needs root; skips otherwise).
teleop_add_gtest_case(scale_overload scale_test FILTER Overload.* LABELS "scale;integration" TIMEOUT 120 RUN_SERIAL)
