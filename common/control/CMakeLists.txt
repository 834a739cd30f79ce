# Header-only: every law is a template so identification can instantiate it with ceres::Jet.
teleop_add_library(control INTERFACE PUBLIC_DEPS teleop::math teleop::config)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
