# Cyclone DDS backend tests: real Cyclone over loopback UDP, domains 150-152 only.
teleop_add_gtest(transport_cyclonedds_test
  SOURCES cyclonedds_test.cpp
  LIBS teleop::transport
  LABELS cyclonedds
  TIMEOUT 180)

# A Fast DDS rogue (common/transport/test/fastdds/rogue_writer.cpp) publishes malformed
# teleop_msgs::Reference payloads at a Cyclone subscriber of ours.
if(TARGET fastdds_rogue_writer)
  teleop_add_gtest(transport_cyclonedds_rogue_test
    SOURCES cyclonedds_rogue_test.cpp
    LIBS teleop::transport
    LABELS cyclonedds
    TIMEOUT 180)
  add_dependencies(transport_cyclonedds_rogue_test fastdds_rogue_writer)
  set_property(TEST transport_cyclonedds_rogue_test APPEND PROPERTY ENVIRONMENT
    "TELEOP_ROGUE_WRITER=$<TARGET_FILE:fastdds_rogue_writer>")
endif()
