# teleop-log: info / export / recover for session recordings (see main.cpp).
add_executable(teleop-log main.cpp)
target_link_libraries(teleop-log PRIVATE teleop::log teleop::runtime CLI11::CLI11)  # runtime: process_signals.hpp
target_compile_options(teleop-log PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-log RUNTIME DESTINATION bin COMPONENT tools)

if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(teleop_log_cli_test SOURCES test/cli_test.cpp LIBS teleop::log TIMEOUT 60)
  target_compile_definitions(teleop_log_cli_test PRIVATE TELEOP_LOG_CLI="$<TARGET_FILE:teleop-log>")
  # The old-format writer (log test helpers) for the backward-compatibility case.
  target_include_directories(teleop_log_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/common/log/test)
  add_dependencies(teleop_log_cli_test teleop-log)
endif()
