# Arming on a two-way link: real teleop-station / teleop-vehicle processes over real DDS, the
# station -> vehicle stream taken down by the services' own link layer. DDS domains 170..179.
# ~5 s and ~7 s; RUN_SERIAL: the arming delay is bounded in milliseconds.
add_executable(arming_test arming_test.cpp)
target_link_libraries(arming_test PRIVATE teleop_integration_harness GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_options(arming_test PRIVATE ${TELEOP_WARNINGS})
add_dependencies(arming_test teleop-station teleop-vehicle)
teleop_add_gtest_case(arming_one_way_never_arms arming_test FILTER Arming.OneWayLinkNeverArms
                      LABELS "arming;integration" TIMEOUT 60 RUN_SERIAL)
teleop_add_gtest_case(arming_within_one_round_trip arming_test FILTER Arming.ArmsWithinOneRoundTripOnceTheLinkClears
                      LABELS "arming;integration" TIMEOUT 60 RUN_SERIAL)
