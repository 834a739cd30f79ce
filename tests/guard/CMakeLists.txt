# The deployed-config guard: every lockstep suite runs the deployed parameters except the
# keys it names.
teleop_add_gtest(deployed_config_guard_test SOURCES deployed_config_guard_test.cpp
                 LIBS teleop_stability_suite teleop_coupling_eval TIMEOUT 60)
