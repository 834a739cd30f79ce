# Small helpers shared by every module. One line registers a library, a test or a benchmark.

set(TELEOP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
if(TELEOP_WERROR)
  list(APPEND TELEOP_WARNINGS -Werror)
endif()

# The include root of the library defined in the current common/<folder>: a directory of the
# build tree holding one symlink, <root>/<folder> -> common/<folder>. Headers are included as
# "<folder>/<header>.hpp" as before, but a library (and whatever links it) sees only its own
# folder and those of the libraries it links: a header of a layer above is not found, so a
# dependency that runs up the layers fails to compile. Libraries outside common/ (services)
# export their own folder themselves. A folder nested in another module's (devices/mujoco in
# devices) is seen by that module too: the nesting is the only way up left open.
function(teleop_include_root target module scope)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR}/common ${CMAKE_CURRENT_SOURCE_DIR})
  if(folder MATCHES "^\\.\\." OR folder STREQUAL "")
    return()
  endif()
  set(root ${PROJECT_BINARY_DIR}/include/${module})
  get_filename_component(parent ${root}/${folder} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(REMOVE ${root}/${folder})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${root}/${folder} SYMBOLIC)
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${root}>)
endfunction()

# teleop_add_library(<module> [INTERFACE] SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Builds teleop_<module> with alias teleop::<module>; headers are included as
# "<folder>/<header>.hpp", <folder> relative to common/ (teleop_include_root).
function(teleop_add_library module)
  cmake_parse_arguments(ARG "INTERFACE" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target teleop_${module})
  if(ARG_INTERFACE)
    add_library(${target} INTERFACE)
    teleop_include_root(${target} ${module} INTERFACE)
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
  else()
    add_library(${target} ${ARG_SOURCES})
    teleop_include_root(${target} ${module} PUBLIC)
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_options(${target} PRIVATE ${TELEOP_WARNINGS})
  endif()
  add_library(teleop::${module} ALIAS ${target})
endfunction()

# teleop_add_gtest_case(<name> <executable> [FILTER <gtest filter>] [LABELS ...] [TIMEOUT s]
#                       [QUIET | RUN_SERIAL]): a ctest entry running <executable> (one gtest filter
# of it, so the cases of one process-spawning program spread over cores). Default timeout 90 s.
# Tests that need quiet cores (1 kHz station/vehicle pairs, netns pairs) carry the label
# "quiet" and the resource lock teleop_quiet_cores, so no two of them run side by side under
# ctest -j. QUIET: that only, the other tests still run beside it. RUN_SERIAL: also nothing
# else beside it (the pairs whose 100 ms watchdog and contact-force timings a parallel test
# disturbs: measured, a push-and-slide beside other tests repeats its push, 45 s instead of
# 23 s, and the 5 s outage met its feedback outage before contact).
set(TELEOP_QUIET_LOCK teleop_quiet_cores)
function(teleop_mark_quiet name)
  set_property(TEST ${name} APPEND PROPERTY LABELS quiet)
  set_property(TEST ${name} APPEND PROPERTY RESOURCE_LOCK ${TELEOP_QUIET_LOCK})
endfunction()

function(teleop_add_gtest_case name executable)
  cmake_parse_arguments(ARG "RUN_SERIAL;QUIET" "FILTER;TIMEOUT" "LABELS" ${ARGN})
  if(ARG_FILTER)
    add_test(NAME ${name} COMMAND ${executable} --gtest_filter=${ARG_FILTER})
  else()
    add_test(NAME ${name} COMMAND ${executable})
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 90)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "TELEOP_SOURCE_DIR=${PROJECT_SOURCE_DIR};TELEOP_BINARY_DIR=${PROJECT_BINARY_DIR}")
  if(ARG_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  if(ARG_RUN_SERIAL)
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
  if(ARG_QUIET OR ARG_RUN_SERIAL)
    teleop_mark_quiet(${name})
  endif()
endfunction()

# teleop_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s] [QUIET | RUN_SERIAL]):
# a gtest executable and its ctest entry (default timeout 120 s).
function(teleop_add_gtest name)
  cmake_parse_arguments(ARG "RUN_SERIAL;QUIET" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_options(${name} PRIVATE ${TELEOP_WARNINGS})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(serial "")
  if(ARG_RUN_SERIAL)
    set(serial RUN_SERIAL)
  elseif(ARG_QUIET)
    set(serial QUIET)
  endif()
  teleop_add_gtest_case(${name} ${name} TIMEOUT ${ARG_TIMEOUT} LABELS ${ARG_LABELS} ${serial})
endfunction()

# teleop_add_benchmark(<name> SOURCES ... [LIBS ...]): a program, never a test.
function(teleop_add_benchmark name)
  cmake_parse_arguments(ARG "GOOGLE" "" "SOURCES;LIBS" ${ARGN})
  if(NOT TELEOP_BUILD_BENCHMARKS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} Threads::Threads)
  if(ARG_GOOGLE)
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  target_compile_options(${name} PRIVATE ${TELEOP_WARNINGS})
endfunction()
