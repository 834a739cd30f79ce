teleop_add_gtest(identify_test SOURCES identify_test.cpp
  LIBS teleop::identify_synthetic yaml-cpp TIMEOUT 120)
teleop_add_gtest(identify_coverage_test SOURCES coverage_test.cpp
  LIBS teleop::identify_synthetic TIMEOUT 120)
teleop_add_gtest(identify_montecarlo_test SOURCES montecarlo_test.cpp
  LIBS teleop::identify_synthetic teleop::stats TIMEOUT 120)
