teleop_add_library(vehicle SOURCES vehicle_core.cpp tiltrotor_allocation.cpp pose_estimator.cpp PUBLIC_DEPS teleop::control teleop::msgs teleop::passivity)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
