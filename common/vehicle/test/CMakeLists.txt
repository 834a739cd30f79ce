teleop_add_gtest(vehicle_core_test SOURCES vehicle_core_test.cpp LIBS teleop::vehicle LABELS unit TIMEOUT 60)
# Both cores under the allocation guard (it replaces the binary's global operator new).
teleop_add_gtest(core_no_alloc_test SOURCES no_alloc_test.cpp
                 LIBS teleop::station teleop::vehicle teleop::alloc_guard LABELS unit TIMEOUT 60)
teleop_add_gtest(tiltrotor_allocation_test SOURCES tiltrotor_allocation_test.cpp pose_estimator_test.cpp
                 LIBS teleop::vehicle LABELS unit TIMEOUT 60)
