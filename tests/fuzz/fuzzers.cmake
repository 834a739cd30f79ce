# The fuzz targets; included by CMakeLists.txt here (TELEOP_BUILD_FUZZERS with tests on) or
# by project_hook.cmake (the run_fuzz.sh build, tests off). Paths are relative to this file,
# binaries go to <build>/fuzz/ in both cases.
get_property(_fuzz_added GLOBAL PROPERTY TELEOP_FUZZ_ADDED)
if(_fuzz_added)
  return()
endif()
set_property(GLOBAL PROPERTY TELEOP_FUZZ_ADDED TRUE)
set(_fuzz_dir ${CMAKE_CURRENT_LIST_DIR})
set(_fuzz_out ${CMAKE_BINARY_DIR}/fuzz)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "TELEOP_BUILD_FUZZERS needs clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} "
                  "found: no fuzz targets. Use tests/fuzz/run_fuzz.sh.")
  return()
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING "CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link,address,undefined: the "
                  "libraries under test get no coverage feedback or sanitizers (run_fuzz.sh sets it)")
endif()
set(TELEOP_FUZZ_TARGETS_DEFINED TRUE)
set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

add_custom_target(teleop_fuzzers)
function(teleop_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  list(TRANSFORM ARG_SOURCES PREPEND ${_fuzz_dir}/ REGEX "^[^/]")
  add_executable(fuzz_${name} ${ARG_SOURCES})
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_fuzz_out})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_include_directories(fuzz_${name} PRIVATE ${_fuzz_dir})
  target_compile_options(fuzz_${name} PRIVATE ${TELEOP_WARNINGS} ${_fuzz_flags})
  target_link_options(fuzz_${name} PRIVATE ${_fuzz_flags})
  add_dependencies(teleop_fuzzers fuzz_${name})
endfunction()

teleop_add_fuzzer(cdr_validate SOURCES fuzz_cdr_validate.cpp LIBS teleop::log teleop::safety)
teleop_add_fuzzer(config SOURCES fuzz_config.cpp LIBS teleop::config)
teleop_add_fuzzer(scenario SOURCES fuzz_scenario.cpp LIBS teleop::sim)
teleop_add_fuzzer(mcap_reader SOURCES fuzz_mcap_reader.cpp LIBS teleop::log)

# The Fast DDS safe TopicDataTypes are private to the backend; their source is compiled in
# directly so the target does not pull in the whole transport (both vendors).
set(_fastdds_types ${PROJECT_SOURCE_DIR}/common/transport/fastdds/fastdds_types.cpp)
if(EXISTS ${_fastdds_types} AND TARGET teleop_idl_fastdds)
  teleop_add_fuzzer(fastdds_deserialize
    SOURCES fuzz_fastdds_deserialize.cpp ${_fastdds_types}
    LIBS teleop::log teleop::safety teleop_idl_fastdds)
  # The backend's own headers (transport/fastdds/...), without linking the transport library.
  target_include_directories(fuzz_fastdds_deserialize PRIVATE ${PROJECT_BINARY_DIR}/include/transport)
else()
  message(STATUS "fuzz: no common/transport/fastdds/fastdds_types.cpp: fastdds_deserialize skipped")
endif()

# Seeds come from the project's own writers; built with the same flags as the libraries.
add_executable(teleop_fuzz_make_seeds ${_fuzz_dir}/make_seeds.cpp)
set_target_properties(teleop_fuzz_make_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_fuzz_out})
target_link_libraries(teleop_fuzz_make_seeds PRIVATE teleop::log)
target_compile_options(teleop_fuzz_make_seeds PRIVATE ${TELEOP_WARNINGS})
add_dependencies(teleop_fuzzers teleop_fuzz_make_seeds)
