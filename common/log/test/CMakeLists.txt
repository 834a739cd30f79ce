# field_list_test also builds the vendor converters' field helpers (transport/<vendor>/*_fields.hpp).
teleop_add_gtest(log_cdr_test SOURCES cdr_test.cpp foxglove_cdr_test.cpp field_list_test.cpp LIBS teleop::log teleop::transport)
teleop_add_gtest(log_recorder_test SOURCES recorder_test.cpp format_version_test.cpp LIBS teleop::log teleop::test_support TIMEOUT 60)
teleop_add_gtest(log_reader_robustness_test SOURCES reader_robustness_test.cpp LIBS teleop::log
  TIMEOUT 60)

# The SIGKILL test forks and execs this writer, kills it at random points, then recovers.
add_executable(log_crash_writer crash_writer.cpp)
target_link_libraries(log_crash_writer PRIVATE teleop::log)
target_compile_options(log_crash_writer PRIVATE ${TELEOP_WARNINGS})
find_package(nlohmann_json 3 REQUIRED)
# Independent check: the reference TypeScript reader (@mcap/core, tests/tools) must accept
# our files and see the channels, schemas and counts we wrote.
find_program(TELEOP_NODE node)
set(_log_node_defs TELEOP_NODE="${TELEOP_NODE}"
  TELEOP_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tests/tools/mcap_check.mjs"
  TELEOP_OMGIDL_DECODE="${PROJECT_SOURCE_DIR}/tests/tools/omgidl_decode.mjs"
  TELEOP_MCAP_SEEK="${PROJECT_SOURCE_DIR}/tests/tools/mcap_seek.mjs")

teleop_add_gtest(log_crash_test SOURCES crash_test.cpp LIBS teleop::log TIMEOUT 90)
target_compile_definitions(log_crash_test PRIVATE ${_log_node_defs}
  TELEOP_LOG_CRASH_WRITER="$<TARGET_FILE:log_crash_writer>")
add_dependencies(log_crash_test log_crash_writer)

teleop_add_gtest(log_mcap_check_test SOURCES mcap_check_test.cpp
  LIBS teleop::log nlohmann_json::nlohmann_json TIMEOUT 60)
target_compile_definitions(log_mcap_check_test PRIVATE ${_log_node_defs})
