# Bottom-up: each module may only use the ones added before it.
# The tests' allocation guard first: it uses nothing, and tests of every module link it.
if(TELEOP_BUILD_TESTS)
  add_subdirectory(testing)
endif()
add_subdirectory(msgs)
add_subdirectory(stats)
add_subdirectory(math)
add_subdirectory(transport)
add_subdirectory(config)  # the dds: section parses into transport::ParticipantConfig
# link and runtime use none of the device, core or sim modules; the device backends use the
# runtime's triple buffer, so they come after it.
foreach(module safety control log live sim link runtime devices devices/spacenav devices/plugin passivity station vehicle devices/mujoco identify)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
