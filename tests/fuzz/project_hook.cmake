# Included by run_fuzz.sh's clang configure as CMAKE_PROJECT_teleop_INCLUDE, so the fuzz
# build can keep TELEOP_BUILD_TESTS=OFF (the top CMakeLists only enters tests/ with tests
# on). Adds tests/fuzz after the whole project is configured, unless something already did.
function(_teleop_fuzz_add_late)
  get_property(added GLOBAL PROPERTY TELEOP_FUZZ_ADDED)
  if(NOT added)
    add_subdirectory(${CMAKE_SOURCE_DIR}/tests/fuzz ${CMAKE_BINARY_DIR}/tests/fuzz)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL _teleop_fuzz_add_late)
