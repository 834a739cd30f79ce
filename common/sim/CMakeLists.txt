# Simulated devices behind the interfaces a hardware driver would implement: scenario-driven
# operator, admittance haptic arm, OMAV plant, contact world, F/T sensor. Seeded, deterministic.
teleop_add_library(sim
  SOURCES scenario.cpp world.cpp operator.cpp haptic_arm.cpp omav.cpp contact.cpp ft_sensor.cpp
  PUBLIC_DEPS teleop::math teleop::control teleop::config
  PRIVATE_DEPS yaml-cpp)

if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(teleop_sim_test
    SOURCES test/scenario_test.cpp test/operator_arm_test.cpp test/omav_test.cpp
            test/contact_test.cpp test/push_and_slide_test.cpp
    LIBS teleop::sim
    LABELS unit
    TIMEOUT 60)
  # Lets the test binary find deploy/scenarios when run outside ctest.
  target_compile_definitions(teleop_sim_test PRIVATE
    TELEOP_SOURCE_DIR_FALLBACK="${PROJECT_SOURCE_DIR}")
endif()

teleop_add_benchmark(teleop_sim_bench GOOGLE
  SOURCES test/sim_bench.cpp
  LIBS teleop::sim)
