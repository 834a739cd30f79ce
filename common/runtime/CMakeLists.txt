# teleop::runtime: the real-time runner (1 kHz absolute-deadline thread), the node ports and
# their DDS side (inbox/outbox behind the publisher thread).
teleop_add_library(runtime
  SOURCES realtime_loop.cpp dds_bridge.cpp
  PUBLIC_DEPS teleop::transport teleop::safety teleop::link teleop::msgs teleop::stats Threads::Threads)
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(runtime_realtime_test SOURCES test/realtime_test.cpp LIBS teleop::runtime teleop::test_support)
  teleop_add_gtest(runtime_inbox_test SOURCES test/inbox_test.cpp LIBS teleop::runtime)
endif()
