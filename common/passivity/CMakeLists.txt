# teleop::passivity: time-domain passivity observer/controller for the delayed link ports.
teleop_add_library(passivity SOURCES tdpa.cpp PUBLIC_DEPS teleop::math teleop::config)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(passivity_tdpa_test SOURCES test/tdpa_test.cpp LIBS teleop::passivity teleop::alloc_guard)
endif()
