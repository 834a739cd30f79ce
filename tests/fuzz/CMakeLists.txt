# libFuzzer targets (ASan + UBSan) for everything that parses outside input: received samples
# (our CDR decoder + validation, Fast DDS deserialize), configs, scenarios and MCAP logs.
# See README.md. Two roles:
#   * in the clang build that run_fuzz.sh configures (TELEOP_BUILD_FUZZERS=ON): the fuzz
#     targets and the seed writer;
#   * in the normal (g++) build with tests: the ctest 'fuzz_smoke' that runs run_fuzz.sh,
#     which does the clang build in ${CMAKE_BINARY_DIR}/fuzz-build, and a unit test of the
#     MCAP reader's from-memory entry point the reader target uses.
set_property(GLOBAL PROPERTY TELEOP_FUZZ_ADDED TRUE)

if(TELEOP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "TELEOP_BUILD_FUZZERS needs clang (libFuzzer); ${CMAKE_CXX_COMPILER_ID} "
                    "found: no fuzz targets. Use tests/fuzz/run_fuzz.sh.")
    return()
  endif()
  if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    message(WARNING "CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link,address,undefined: the "
                    "libraries under test get no coverage feedback or sanitizers (run_fuzz.sh sets it)")
  endif()
  set(_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)

  add_custom_target(teleop_fuzzers)
  function(teleop_add_fuzzer name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(fuzz_${name} ${ARG_SOURCES})
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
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
  else()
    message(STATUS "fuzz: no common/transport/fastdds/fastdds_types.cpp: fastdds_deserialize skipped")
  endif()

  # Seeds come from the project's own writers; built with the same flags as the libraries.
  add_executable(teleop_fuzz_make_seeds make_seeds.cpp)
  target_link_libraries(teleop_fuzz_make_seeds PRIVATE teleop::log)
  target_compile_options(teleop_fuzz_make_seeds PRIVATE ${TELEOP_WARNINGS})
  add_dependencies(teleop_fuzzers teleop_fuzz_make_seeds)
  return()
endif()

if(TELEOP_BUILD_TESTS)
  teleop_add_gtest(fuzz_reader_memory_test SOURCES reader_memory_test.cpp LIBS teleop::log
                   LABELS unit TIMEOUT 30)
  # Smoke: >= 10^6 executions per target, regressions replayed, the clang build included.
  add_test(NAME fuzz_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh --smoke
                   --build-dir ${CMAKE_BINARY_DIR}/fuzz-build)
  set_tests_properties(fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 480 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
endif()
