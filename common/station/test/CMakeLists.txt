teleop_add_gtest(station_core_test SOURCES station_core_test.cpp LIBS teleop::station LABELS unit TIMEOUT 60)
