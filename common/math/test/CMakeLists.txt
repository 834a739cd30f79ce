teleop_add_gtest(math_lie_test SOURCES lie_test.cpp LIBS teleop::math LABELS unit TIMEOUT 60)
