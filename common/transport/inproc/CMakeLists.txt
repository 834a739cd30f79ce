target_sources(teleop_transport PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/inproc_participant.cpp)
