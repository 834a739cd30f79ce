teleop_add_gtest(transport_inproc_test SOURCES inproc_test.cpp LIBS teleop::transport)
teleop_add_gtest(transport_peer_authentication_test SOURCES peer_authentication_test.cpp LIBS teleop::transport)
# ~1 s: both vendors refuse a participant when every slot of dds.max_pairs is taken.
teleop_add_gtest(transport_participant_slots_test SOURCES participant_slots_test.cpp LIBS teleop::transport LABELS transport TIMEOUT 60)
# Vendor-specific tests (they may use the vendor API directly, e.g. a rogue writer).
foreach(v fastdds cyclonedds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${v}/CMakeLists.txt)
    add_subdirectory(${v})
  endif()
endforeach()
