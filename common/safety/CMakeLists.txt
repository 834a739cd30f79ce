teleop_add_library(safety SOURCES validation.cpp PUBLIC_DEPS teleop::msgs)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(safety_test SOURCES test/validation_test.cpp LIBS teleop::safety)
endif()
