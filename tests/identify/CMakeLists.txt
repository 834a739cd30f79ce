# teleop-identify: the tool on synthetic logs (fast, every input rule) and end to end on a log
# the real services record over DDS (label identify).
add_library(teleop_identify_synthetic_logs STATIC synthetic_logs.cpp)
target_link_libraries(teleop_identify_synthetic_logs PUBLIC teleop::log teleop::sim)
target_compile_options(teleop_identify_synthetic_logs PRIVATE ${TELEOP_WARNINGS})

teleop_add_gtest(identify_tool_test SOURCES identify_tool_test.cpp
  LIBS teleop_identify_tool teleop_identify_synthetic_logs teleop::test_support yaml-cpp
  LABELS identify TIMEOUT 120)
# The old-format writer (log test helpers) for the backward-compatibility case.
target_include_directories(identify_tool_test PRIVATE ${PROJECT_SOURCE_DIR}/common/log/test)

# ~40 s: a 34 s two-process run, then the tool. RUN_SERIAL: a 1 kHz loop descheduled by a
# parallel build makes stalls (the tool cuts the series there, but the run gets shorter).
teleop_add_gtest(identify_e2e_test SOURCES identify_e2e_test.cpp
  LIBS teleop_integration_harness teleop::node yaml-cpp LABELS identify TIMEOUT 240 RUN_SERIAL)
add_dependencies(identify_e2e_test teleop-station teleop-vehicle teleop-identify)

# Not a test: time to read + identify a 60 s, 1 kHz recording of both sides (no bootstrap).
teleop_add_benchmark(identify_log_bench SOURCES identify_log_bench.cpp
  LIBS teleop_identify_tool teleop_identify_synthetic_logs teleop::test_support)
