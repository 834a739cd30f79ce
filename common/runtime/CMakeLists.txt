# teleop::runtime: the real-time runner (1 kHz thread, DDS bridge) and the lockstep runner.
file(GLOB lockstep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lockstep*.cpp)
teleop_add_library(runtime
  SOURCES realtime_loop.cpp dds_bridge.cpp ${lockstep_sources}
  PUBLIC_DEPS teleop::transport teleop::safety Threads::Threads)
if(lockstep_sources)
  target_link_libraries(teleop_runtime PUBLIC teleop::station teleop::vehicle teleop::sim)
endif()
if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(runtime_realtime_test SOURCES test/realtime_test.cpp LIBS teleop::runtime)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/CMakeLists.txt)
    add_subdirectory(test)
  endif()
endif()
