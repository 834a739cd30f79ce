# teleop::node: the station and vehicle nodes (core + device + ports + telemetry + summary),
# their config loaders, and the two hosts that drive them: the real-time host (1 kHz thread,
# DDS) and the lockstep host (virtual clock, impairment model). The executables are
# config + node + host; the suites use the lockstep host on the deployed configs.
teleop_add_library(node
  SOURCES station_config.cpp vehicle_config.cpp station_node.cpp vehicle_node.cpp summary.cpp
          realtime_host.cpp lockstep_host.cpp
  PUBLIC_DEPS teleop::service teleop::station teleop::vehicle teleop::devices teleop::safety teleop::runtime)
target_include_directories(teleop_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(teleop_node PRIVATE TELEOP_NODE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(lockstep_test SOURCES test/lockstep_test.cpp LIBS teleop::node LABELS integration TIMEOUT 300)
endif()
teleop_add_benchmark(lockstep_bench GOOGLE SOURCES bench/lockstep_bench.cpp LIBS teleop::node)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(node_equivalence_test SOURCES test/node_test.cpp LIBS teleop::node TIMEOUT 120)
  target_compile_definitions(node_equivalence_test PRIVATE TELEOP_NODE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Both nodes' cycle() under the allocation guard, every aid on (lockstep, ~1 s).
  teleop_add_gtest(node_no_alloc_test SOURCES test/node_no_alloc_test.cpp LIBS teleop::node teleop::alloc_guard
                   LABELS unit TIMEOUT 60)
endif()
if(TELEOP_BUILD_TESTS)
  # Two processes over DDS (domain 172), ~10 s: the summary's round-trip percentiles at 2 s.
  teleop_add_gtest(rtt_summary_test SOURCES test/rtt_summary_test.cpp
                   LIBS teleop::node teleop::log teleop::stats teleop::test_support LABELS integration dds TIMEOUT 120)
  add_dependencies(rtt_summary_test teleop-station teleop-vehicle)
endif()
if(TELEOP_BUILD_TESTS)
  # Every shipped executable's command line (--help, bad options, exit 2); no run reaches DDS.
  teleop_add_gtest(command_line_test SOURCES test/command_line_test.cpp TIMEOUT 60)
  target_compile_definitions(command_line_test PRIVATE TELEOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TELEOP_STATION="$<TARGET_FILE:teleop-station>" TELEOP_VEHICLE="$<TARGET_FILE:teleop-vehicle>"
    TELEOP_LINKCHECK="$<TARGET_FILE:teleop-linkcheck>" TELEOP_LOG="$<TARGET_FILE:teleop-log>"
    TELEOP_IDENTIFY="$<TARGET_FILE:teleop-identify>")
  add_dependencies(command_line_test teleop-station teleop-vehicle teleop-linkcheck teleop-log teleop-identify)
endif()
if(TELEOP_BUILD_TESTS)
  # ~20 s: the MuJoCo vehicle against the analytic rigid body (docs/mujoco.md).
  teleop_add_gtest(mujoco_ladder_test SOURCES test/mujoco_ladder_test.cpp LIBS teleop::node teleop::mujoco_platform
                   LABELS integration TIMEOUT 180)
endif()
teleop_add_benchmark(mujoco_bench SOURCES bench/mujoco_bench.cpp LIBS teleop::node)
teleop_add_benchmark(mujoco_realism_walk SOURCES bench/mujoco_realism_walk.cpp LIBS teleop::node teleop::mujoco_platform)
# docs/config.md, generated from the parameter lists; the test fails when the page is stale.
add_executable(teleop-config-reference config_reference.cpp)
target_link_libraries(teleop-config-reference PRIVATE teleop::node)
target_compile_options(teleop-config-reference PRIVATE ${TELEOP_WARNINGS})
if(TELEOP_BUILD_TESTS)
  add_test(NAME config_reference
           COMMAND sh -c "\"$1\" | diff -u \"$2\" - || { echo 'docs/config.md is stale: run teleop-config-reference > docs/config.md'; exit 1; }"
                   config_reference $<TARGET_FILE:teleop-config-reference> ${PROJECT_SOURCE_DIR}/docs/config.md)
  set_tests_properties(config_reference PROPERTIES LABELS unit TIMEOUT 30)
endif()
