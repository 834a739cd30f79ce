# The SDK as a user sees it: the example out-of-tree plugin (examples/haptic_plugin) built as
# its own CMake project against `cmake --install --component sdk` (fixture, ~10 s), then loaded
# by the station's device factory.
set(work ${PROJECT_BINARY_DIR}/sdk_test)
add_test(NAME sdk_example_plugin_build
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build_example_plugin.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR}/examples/haptic_plugin ${work})
set_tests_properties(sdk_example_plugin_build PROPERTIES FIXTURES_SETUP sdk_example TIMEOUT 120 LABELS sdk)
teleop_add_gtest(sdk_example_plugin_test SOURCES example_plugin_test.cpp LIBS teleop::devices LABELS sdk TIMEOUT 30)
target_compile_definitions(sdk_example_plugin_test PRIVATE EXAMPLE_PLUGIN="${work}/build/libscripted_haptic.so")
set_tests_properties(sdk_example_plugin_test PROPERTIES FIXTURES_REQUIRED sdk_example)
