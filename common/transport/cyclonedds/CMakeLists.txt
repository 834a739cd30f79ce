# Cyclone DDS 0.10 backend (C API). Every Cyclone header stays inside this folder.
target_sources(teleop_transport PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_participant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_xml.cpp)
target_link_libraries(teleop_transport PRIVATE teleop_idl_cyclonedds)
# Both vendors generate a teleop_msgs.h and teleop_transport sees both generated folders,
# so ours is included by a path that names the vendor: "cyclonedds/teleop_msgs.h".
get_target_property(_teleop_cyc_idl_dir teleop_idl_cyclonedds INTERFACE_INCLUDE_DIRECTORIES)
get_filename_component(_teleop_idl_gen_root "${_teleop_cyc_idl_dir}" DIRECTORY)
target_include_directories(teleop_transport SYSTEM PRIVATE ${_teleop_idl_gen_root})
