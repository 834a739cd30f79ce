# The probe plugin in three builds: a good one and two that must be refused at start-up.
foreach(variant probe_plugin probe_no_read_plugin probe_abi_99_plugin)
  add_library(${variant} MODULE probe_plugin.cpp)
  target_link_libraries(${variant} PRIVATE teleop::driver_abi)
endforeach()
target_compile_definitions(probe_no_read_plugin PRIVATE PROBE_OMIT_READ)
target_compile_definitions(probe_abi_99_plugin PRIVATE PROBE_ABI_VERSION=99u)

teleop_add_gtest(plugin_host_test SOURCES plugin_host_test.cpp LIBS teleop::plugin ${CMAKE_DL_LIBS} TIMEOUT 60)
add_dependencies(plugin_host_test probe_plugin probe_no_read_plugin probe_abi_99_plugin)
target_compile_definitions(plugin_host_test PRIVATE
  PROBE_PLUGIN="$<TARGET_FILE:probe_plugin>"
  PROBE_NO_READ_PLUGIN="$<TARGET_FILE:probe_no_read_plugin>"
  PROBE_ABI_99_PLUGIN="$<TARGET_FILE:probe_abi_99_plugin>")
