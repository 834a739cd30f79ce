# Every shell command README.md shows, run as written (readme_commands_test.py says how each
# is shortened); ~20 s, in its own network namespaces.
add_executable(readme_identify_logs identify_logs.cpp)
target_link_libraries(readme_identify_logs PRIVATE teleop_identify_synthetic_logs)
target_include_directories(readme_identify_logs PRIVATE ${PROJECT_SOURCE_DIR}/tests/identify)
add_test(NAME readme_commands_test
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(readme_commands_test PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "integration;dds")
# It runs a station/vehicle pair in two network namespaces: never beside another quiet test.
teleop_mark_quiet(readme_commands_test)
