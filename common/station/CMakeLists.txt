teleop_add_library(station SOURCES station_core.cpp delay_scaling.cpp decoupling.cpp coupling_metrics.cpp PUBLIC_DEPS teleop::control teleop::msgs teleop::passivity)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
