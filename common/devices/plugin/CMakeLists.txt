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
  PUBLIC_DEPS teleop::devices teleop::config teleop::driver_abi
  PRIVATE_DEPS ${CMAKE_DL_LIBS})
# The registry (teleop::devices, registry.cpp) lists this backend: a cycle between static
# libraries, which CMake links as such.
target_link_libraries(teleop_devices PRIVATE teleop_plugin)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
