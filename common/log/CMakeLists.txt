# teleop_log: crash-safe MCAP recorder, reader and recovery (see recorder.hpp, reader.hpp).

# The IDL texts become the omgidl schemas of the recorded channels. They are embedded in the
# library at configure time (re-run automatically when an IDL file changes), so a deployed
# binary does not need the source tree.
if(DEFINED TELEOP_IDL_FILE)
  set(_log_msgs_idl ${TELEOP_IDL_FILE})
else()
  set(_log_msgs_idl ${PROJECT_SOURCE_DIR}/idl/teleop_msgs.idl)
endif()
set(_log_signals_idl ${PROJECT_SOURCE_DIR}/idl/teleop_signals.idl)
set(_log_foxglove_idl ${PROJECT_SOURCE_DIR}/idl/foxglove.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_log_msgs_idl} ${_log_signals_idl}
  ${_log_foxglove_idl})

function(_teleop_log_embed out_var file)
  file(READ ${file} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  set(${out_var} "${bytes}" PARENT_SCOPE)
endfunction()
_teleop_log_embed(TELEOP_LOG_MSGS_IDL_BYTES ${_log_msgs_idl})
_teleop_log_embed(TELEOP_LOG_SIGNALS_IDL_BYTES ${_log_signals_idl})
_teleop_log_embed(TELEOP_LOG_FOXGLOVE_IDL_BYTES ${_log_foxglove_idl})
configure_file(idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_text.cpp @ONLY)

# Chunk compression (zstd, lz4 frames): Debian's libzstd-dev / liblz4-dev, found through their
# pkg-config files; only teleop_log links them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TELEOP_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(TELEOP_LZ4 REQUIRED IMPORTED_TARGET liblz4)

teleop_add_library(log
  SOURCES
    cdr.cpp
    compression.cpp
    mcap_format.cpp
    recorder.cpp
    reader.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_text.cpp
  PUBLIC_DEPS teleop::msgs Threads::Threads
  PRIVATE_DEPS PkgConfig::TELEOP_ZSTD PkgConfig::TELEOP_LZ4)

if(TELEOP_BUILD_TESTS)
  add_subdirectory(test)
endif()
teleop_add_benchmark(log_recorder_bench SOURCES bench/recorder_bench.cpp LIBS teleop::log teleop::stats)
