# libFuzzer targets (ASan + UBSan) for everything that parses outside input: received samples
# (our CDR decoder + validation, Fast DDS deserialize), configs, scenarios and MCAP logs.
# See README.md. Two roles:
#   * in the clang build that run_fuzz.sh configures (TELEOP_BUILD_FUZZERS=ON): the fuzz
#     targets and the seed writer;
#   * in the normal (g++) build with tests: the ctest 'fuzz_smoke' that runs run_fuzz.sh,
#     which does the clang build in ${CMAKE_BINARY_DIR}/fuzz-build, and a unit test of the
#     MCAP reader's from-memory entry point the reader target uses.
if(TELEOP_BUILD_FUZZERS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/fuzzers.cmake)
endif()

# Not in a clang fuzz build itself: the smoke test would start a build inside the build.
if(TELEOP_BUILD_TESTS AND NOT TELEOP_FUZZ_TARGETS_DEFINED)
  teleop_add_gtest(fuzz_reader_memory_test SOURCES reader_memory_test.cpp LIBS teleop::log
                   LABELS unit TIMEOUT 30)
  # Smoke: 10^6 executions per target (10^5 for the YAML ones, see README.md), regressions
  # replayed, the clang build included (about 7 min when clean on a loaded machine).
  add_test(NAME fuzz_smoke
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh --smoke
                   --build-dir ${CMAKE_BINARY_DIR}/fuzz-build)
  set_tests_properties(fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE
                       SKIP_RETURN_CODE 77)
endif()
