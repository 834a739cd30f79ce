# The driver plugin ABI (<teleop/driver_abi.h>, installed; the only thing a plugin needs) and
# the host side: dlopen, ABI check, timed and guarded calls, the haptic and platform adapters.
include(GNUInstallDirs)
add_library(teleop_driver_abi INTERFACE)
target_include_directories(teleop_driver_abi INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(teleop::driver_abi ALIAS teleop_driver_abi)

teleop_add_library(plugin
  SOURCES call_timer.cpp driver_library.cpp plugin_haptic_device.cpp plugin_platform.cpp
  PUBLIC_DEPS teleop::devices teleop::config teleop::driver_abi teleop::stats
  PRIVATE_DEPS ${CMAKE_DL_LIBS})
# The registries (teleop::devices, registry.cpp and platform_registry.cpp) list these backends: a cycle between static
# libraries, which CMake links as such.
target_link_libraries(teleop_devices PRIVATE teleop_plugin)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
  # Needs the probe plugin and the stand-in spacenavd of the tests.
  teleop_add_benchmark(device_call_bench SOURCES bench/device_call_bench.cpp
    ${PROJECT_SOURCE_DIR}/common/devices/spacenav/test/spacenavd_stand_in.cpp
    LIBS teleop::plugin teleop::spacenav teleop::stats)
  if(TARGET device_call_bench)
    target_include_directories(device_call_bench PRIVATE ${PROJECT_SOURCE_DIR}/common/devices/spacenav/test)
    target_compile_definitions(device_call_bench PRIVATE PROBE_PLUGIN="$<TARGET_FILE:probe_plugin>")
    add_dependencies(device_call_bench probe_plugin)
  endif()
endif()
