teleop_add_gtest(transport_inproc_test SOURCES inproc_test.cpp LIBS teleop::transport)
