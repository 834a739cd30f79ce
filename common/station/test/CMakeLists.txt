teleop_add_gtest(station_core_test SOURCES station_core_test.cpp delay_scaling_test.cpp LIBS teleop::station LABELS unit TIMEOUT 60)
teleop_add_gtest(station_decoupling_test SOURCES decoupling_test.cpp coupling_metrics_test.cpp
                 LIBS teleop::station LABELS unit TIMEOUT 60)
# Reuses the vehicle module's heap guard (it replaces the binary's global operator new).
teleop_add_gtest(station_no_alloc_test
                 SOURCES no_alloc_test.cpp ${PROJECT_SOURCE_DIR}/common/vehicle/test/alloc_guard.cpp
                 LIBS teleop::station LABELS unit TIMEOUT 60)
target_include_directories(station_no_alloc_test PRIVATE ${PROJECT_SOURCE_DIR}/common/vehicle/test)
