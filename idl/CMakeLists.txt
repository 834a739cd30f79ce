include(${CMAKE_CURRENT_SOURCE_DIR}/TeleopIdl.cmake)
teleop_generate_idl(teleop_idl FILES teleop_msgs.idl)

# The IDL text is also the MCAP schema of every recorded message (omgidl encoding).
set(TELEOP_IDL_FILE ${CMAKE_CURRENT_SOURCE_DIR}/teleop_msgs.idl CACHE INTERNAL "")
