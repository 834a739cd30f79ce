teleop_add_gtest(vehicle_core_test SOURCES vehicle_core_test.cpp LIBS teleop::vehicle LABELS unit TIMEOUT 60)
# One binary for both cores: the guard replaces the global operator new of the binary.
teleop_add_gtest(core_no_alloc_test SOURCES no_alloc_test.cpp alloc_guard.cpp
                 LIBS teleop::station teleop::vehicle LABELS unit TIMEOUT 60)
teleop_add_gtest(tiltrotor_allocation_test SOURCES tiltrotor_allocation_test.cpp pose_estimator_test.cpp
                 LIBS teleop::vehicle LABELS unit TIMEOUT 60)
