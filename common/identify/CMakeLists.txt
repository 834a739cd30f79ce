# teleop::identify: offline identification of eq. (2) and (3). The only Ceres user.
find_package(Ceres REQUIRED)
teleop_add_library(identify
  SOURCES identify.cpp fit.cpp intervals.cpp output.cpp
  PUBLIC_DEPS teleop::math
  PRIVATE_DEPS teleop::control teleop::sim teleop::config teleop::stats Ceres::ceres yaml-cpp)

# Synthetic data with known parameters, shared by the tests and the benchmark.
if(TELEOP_BUILD_TESTS OR TELEOP_BUILD_BENCHMARKS)
  teleop_add_library(identify_synthetic
    SOURCES test/synthetic.cpp test/coverage.cpp
    PUBLIC_DEPS teleop::identify teleop::control)
endif()
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(TELEOP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
