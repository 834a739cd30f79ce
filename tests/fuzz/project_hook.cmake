# Included by run_fuzz.sh's clang configure as CMAKE_PROJECT_teleop_INCLUDE, so the fuzz
# build can keep TELEOP_BUILD_TESTS=OFF (the top CMakeLists enters tests/ only with tests
# on). Defines the fuzz targets once the whole project is configured (fuzzers.cmake does
# nothing if tests/fuzz already did).
# A deferred call's arguments are expanded when it runs, hence the variable.
set(TELEOP_FUZZ_LIST_DIR ${CMAKE_CURRENT_LIST_DIR})
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL include ${TELEOP_FUZZ_LIST_DIR}/fuzzers.cmake)
