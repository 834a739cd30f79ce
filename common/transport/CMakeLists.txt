# teleop::transport: the neutral interface plus every backend, all compiled in; the vendor
# is chosen at run time. Each backend folder adds its own sources to this one target and
# links its generated IDL code privately, so no vendor type or header leaks to users.
teleop_add_library(transport
  SOURCES transport.cpp peer_authentication.cpp participant_slots.cpp
  PUBLIC_DEPS teleop::msgs Threads::Threads)
add_subdirectory(inproc)
add_subdirectory(fastdds)
add_subdirectory(cyclonedds)
if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
