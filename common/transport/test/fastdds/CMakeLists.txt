# Fast DDS backend tests: real Fast DDS over loopback UDP (loopback_only, no SHM, no
# intraprocess delivery). Each test binary owns one domain id in 100..149 so parallel ctest
# runs never cross.

# A second process that publishes malformed payloads under a real type name. General on
# purpose (--domain/--topic/--mode/--count): the Cyclone backend's tests reuse it.
add_executable(dds_rogue_writer rogue_writer.cpp fastdds_loopback.cpp)
target_link_libraries(dds_rogue_writer PRIVATE teleop_idl_fastdds fastrtps fastcdr Threads::Threads)
target_compile_options(dds_rogue_writer PRIVATE ${TELEOP_WARNINGS})

# The contract every backend keeps is ../contract_test.cpp; these are Fast DDS only.
teleop_add_gtest(transport_fastdds_setup_test
  SOURCES setup_test.cpp
  LIBS teleop_transport_test_support
  LABELS dds fastdds TIMEOUT 60)
target_compile_definitions(transport_fastdds_setup_test PRIVATE TEST_DOMAIN_ID=101)

teleop_add_gtest(transport_fastdds_qos_test
  SOURCES qos_test.cpp
  LIBS teleop_transport_test_support
  LABELS dds fastdds TIMEOUT 60)
target_compile_definitions(transport_fastdds_qos_test PRIVATE TEST_DOMAIN_ID=102)

teleop_add_gtest(transport_fastdds_rogue_test
  SOURCES rogue_test.cpp
  LIBS teleop_transport_test_support
  LABELS dds fastdds TIMEOUT 90)
add_dependencies(transport_fastdds_rogue_test dds_rogue_writer)
target_compile_definitions(transport_fastdds_rogue_test PRIVATE TEST_DOMAIN_ID=103
  ROGUE_WRITER_PATH="$<TARGET_FILE:dds_rogue_writer>")

# The raw floor our transport is compared against: ping-pong straight on the Fast DDS API.
teleop_add_benchmark(fastdds_raw_pingpong
  SOURCES raw_pingpong.cpp fastdds_loopback.cpp
  LIBS teleop_idl_fastdds teleop::stats fastrtps fastcdr)

teleop_add_gtest(transport_fastdds_alloc_test
  SOURCES alloc_test.cpp
  LIBS teleop_transport_test_support teleop::alloc_guard
  LABELS dds fastdds TIMEOUT 60)
target_compile_definitions(transport_fastdds_alloc_test PRIVATE TEST_DOMAIN_ID=104)
