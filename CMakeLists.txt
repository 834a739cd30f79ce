cmake_minimum_required(VERSION 3.25)
project(teleop VERSION 0.1.0 LANGUAGES C CXX)

# 6-DoF bilateral teleoperation of an omnidirectional aerial vehicle over DDS.
# Layers (common/<module> -> teleop::<module>) are described in README.md.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# `cmake --install` / cpack install what is built and do not rebuild everything first (CI and
# users build before installing; the package test installs two components of a partial build).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TELEOP_BUILD_TESTS "Build unit and integration tests" ON)
option(TELEOP_BUILD_BENCHMARKS "Build benchmark programs" ON)
option(TELEOP_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(TELEOP_WERROR "Treat compiler warnings as errors (deploy/test.sh turns it on in CI)" OFF)

# ccache, where installed, makes rebuilds and parallel work trees cheap; nothing needs it.
find_program(TELEOP_CCACHE ccache)
if(TELEOP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${TELEOP_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TELEOP_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/common/cmake)
include(TeleopHelpers)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)  # command lines (libcli11-dev, header-only)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CycloneDDS REQUIRED)

if(TELEOP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()
if(TELEOP_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
include(TeleopInstall)    # cmake --install: components station, vehicle, tools, sdk
include(TeleopPackaging)  # cpack: one Debian package per component
if(TELEOP_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(tests/style)  # function length (ctags) and include layering checks
elseif(TELEOP_BUILD_FUZZERS)
  include(tests/fuzz/fuzzers.cmake)  # the clang fuzz build runs without the test suites
endif()
