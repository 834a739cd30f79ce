teleop_add_gtest(station_core_test SOURCES station_core_test.cpp delay_scaling_test.cpp LIBS teleop::station LABELS unit TIMEOUT 60)
teleop_add_gtest(station_decoupling_test SOURCES decoupling_test.cpp coupling_metrics_test.cpp
                 LIBS teleop::station LABELS unit TIMEOUT 60)
teleop_add_gtest(station_no_alloc_test SOURCES no_alloc_test.cpp
                 LIBS teleop::station teleop::alloc_guard LABELS unit TIMEOUT 60)
