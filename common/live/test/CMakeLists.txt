teleop_add_gtest(live_protocol_test SOURCES protocol_test.cpp decimator_test.cpp LIBS teleop::live)
