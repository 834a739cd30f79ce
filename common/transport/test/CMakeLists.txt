teleop_add_gtest(transport_inproc_test SOURCES inproc_test.cpp LIBS teleop::transport)
teleop_add_gtest(transport_peer_authentication_test SOURCES peer_authentication_test.cpp LIBS teleop::transport)
# ~1 s: both vendors refuse a participant when every slot of dds.max_pairs is taken.
teleop_add_gtest(transport_participant_slots_test SOURCES participant_slots_test.cpp LIBS teleop::transport LABELS transport TIMEOUT 60)

# What every transport test shares (transport_test_support.hpp): the event log, the loopback
# participants, the sample factories; bounded waits from tests/support.
add_library(teleop_transport_test_support INTERFACE)
target_include_directories(teleop_transport_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(teleop_transport_test_support INTERFACE teleop::transport teleop::test_support)

# The transport contract, one program for every backend (contract_test.cpp); one ctest entry
# per backend (filter */<backend>) so they run side by side under ctest -j. Fast DDS domain
# 105, Cyclone domain 153 (the vendor folders own 101-104 and 150-152).
add_executable(transport_contract_test contract_test.cpp)
target_link_libraries(transport_contract_test PRIVATE teleop_transport_test_support
  GTest::gtest GTest::gtest_main Threads::Threads)
target_compile_options(transport_contract_test PRIVATE ${TELEOP_WARNINGS})
teleop_add_gtest_case(transport_contract_inproc transport_contract_test FILTER */inproc TIMEOUT 60)
teleop_add_gtest_case(transport_contract_fastdds transport_contract_test FILTER */fastdds
  LABELS "dds;fastdds" TIMEOUT 120)
teleop_add_gtest_case(transport_contract_cyclonedds transport_contract_test FILTER */cyclonedds
  LABELS "dds;cyclonedds" TIMEOUT 120)

# Vendor-specific tests (they may use the vendor API directly, e.g. a rogue writer).
foreach(v fastdds cyclonedds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${v}/CMakeLists.txt)
    add_subdirectory(${v})
  endif()
endforeach()
