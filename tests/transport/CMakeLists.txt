add_executable(transport_echo_peer echo_peer.cpp)
target_link_libraries(transport_echo_peer PRIVATE teleop::transport)
target_compile_options(transport_echo_peer PRIVATE ${TELEOP_WARNINGS})

teleop_add_gtest(transport_round_trip_test SOURCES round_trip_test.cpp
                 LIBS teleop::transport teleop::test_support TIMEOUT 200)
add_dependencies(transport_round_trip_test transport_echo_peer)
