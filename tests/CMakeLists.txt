# Multi-process suites: real vendors over real sockets, one process per participant.
add_subdirectory(support)
foreach(suite transport live integration scale latency netns stability fault fuzz coupling guard security identify sdk packages devices mujoco)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
