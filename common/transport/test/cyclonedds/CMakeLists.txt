# Cyclone DDS backend tests: real Cyclone over loopback UDP, domains 150-152 only. The contract
# every backend keeps is ../contract_test.cpp; these are Cyclone only.
teleop_add_gtest(transport_cyclonedds_test
  SOURCES cyclonedds_test.cpp
  LIBS teleop_transport_test_support
  LABELS cyclonedds
  TIMEOUT 180)

# A Fast DDS rogue (common/transport/test/fastdds/rogue_writer.cpp) publishes malformed
# teleop_msgs::Reference payloads, then valid ones, at a Cyclone subscriber of ours. The
# Fast DDS tests define it (they are configured first); accept either target name.
set(_teleop_rogue "")
if(TARGET fastdds_rogue_writer)
  set(_teleop_rogue fastdds_rogue_writer)
elseif(TARGET dds_rogue_writer)
  set(_teleop_rogue dds_rogue_writer)
endif()
if(_teleop_rogue)
  teleop_add_gtest(transport_cyclonedds_rogue_test
    SOURCES cyclonedds_rogue_test.cpp
    LIBS teleop_transport_test_support
    LABELS cyclonedds
    TIMEOUT 180)
  add_dependencies(transport_cyclonedds_rogue_test ${_teleop_rogue})
  set_property(TEST transport_cyclonedds_rogue_test APPEND PROPERTY ENVIRONMENT
    "TELEOP_ROGUE_WRITER=$<TARGET_FILE:${_teleop_rogue}>")
endif()
