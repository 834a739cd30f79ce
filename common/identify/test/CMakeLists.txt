teleop_add_gtest(identify_test SOURCES identify_test.cpp LIBS teleop::identify_synthetic TIMEOUT 120)
