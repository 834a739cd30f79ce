target_sources(teleop_transport PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_participant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_qos.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_listeners.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_types.cpp)
target_link_libraries(teleop_transport PRIVATE teleop_idl_fastdds)
