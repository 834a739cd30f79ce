teleop_add_gtest(control_test SOURCES reference_test.cpp feedback_test.cpp impedance_test.cpp LIBS teleop::control LABELS unit TIMEOUT 60)
