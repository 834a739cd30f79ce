# teleop_generate_idl(<prefix> FILES a.idl ...)
#
# Generates both vendors' code from the same IDL files, each into its own build folder,
# and yields two linkable targets:
#   <prefix>_fastdds     C++ types + TopicDataTypes from fastddsgen   (links fastrtps)
#   <prefix>_cyclonedds  C types + topic descriptors from idlc        (links CycloneDDS::ddsc)
# Only the matching transport backend links each one; generated code is never committed.
function(teleop_generate_idl prefix)
  cmake_parse_arguments(ARG "" "" "FILES" ${ARGN})
  find_program(FASTDDSGEN fastddsgen REQUIRED)
  find_program(IDLC idlc REQUIRED)

  set(fast_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
  set(cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclonedds)
  file(MAKE_DIRECTORY ${fast_dir} ${cyc_dir})

  set(fast_sources)
  set(cyc_sources)
  foreach(idl ${ARG_FILES})
    get_filename_component(abs ${idl} ABSOLUTE)
    get_filename_component(stem ${idl} NAME_WE)
    set(fast_out ${fast_dir}/${stem}.cxx ${fast_dir}/${stem}.h
                 ${fast_dir}/${stem}PubSubTypes.cxx ${fast_dir}/${stem}PubSubTypes.h)
    add_custom_command(
      OUTPUT ${fast_out}
      # A private temp folder: concurrent fastddsgen runs sharing one clobber each other.
      COMMAND ${CMAKE_COMMAND} -E make_directory ${fast_dir}/tmp
      COMMAND ${FASTDDSGEN} -replace -t ${fast_dir}/tmp -d ${fast_dir} ${abs}
      DEPENDS ${abs}
      COMMENT "fastddsgen ${stem}.idl"
      VERBATIM)
    list(APPEND fast_sources ${fast_out})

    set(cyc_out ${cyc_dir}/${stem}.c ${cyc_dir}/${stem}.h)
    add_custom_command(
      OUTPUT ${cyc_out}
      COMMAND ${IDLC} -o ${cyc_dir} ${abs}
      DEPENDS ${abs}
      COMMENT "idlc ${stem}.idl"
      VERBATIM)
    list(APPEND cyc_sources ${cyc_out})
  endforeach()

  add_library(${prefix}_fastdds STATIC ${fast_sources})
  target_include_directories(${prefix}_fastdds SYSTEM PUBLIC ${fast_dir})
  target_link_libraries(${prefix}_fastdds PUBLIC fastrtps fastcdr)
  set_target_properties(${prefix}_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)

  add_library(${prefix}_cyclonedds STATIC ${cyc_sources})
  target_include_directories(${prefix}_cyclonedds SYSTEM PUBLIC ${cyc_dir})
  target_link_libraries(${prefix}_cyclonedds PUBLIC CycloneDDS::ddsc)
  set_target_properties(${prefix}_cyclonedds PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
