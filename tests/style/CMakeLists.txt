# Code-shape checks: fast (a few seconds together), nothing run but the compiler and ctags.

# No function over 60 lines in common/ and services/ outside deploy/function_length_allow.txt.
add_test(NAME function_length_check
         COMMAND bash ${PROJECT_SOURCE_DIR}/deploy/check_function_length.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(function_length_check PROPERTIES LABELS unit TIMEOUT 60)

# Layering: a library sees only its own include root and those of what it links
# (teleop_include_root in TeleopHelpers.cmake). The same file including a vehicle header is
# built twice: linked to teleop::vehicle it must compile (the control), linked only to
# teleop::math (below the vehicle layer) the include must not be found.
add_library(layering_upward OBJECT EXCLUDE_FROM_ALL upward_include.cpp)
target_link_libraries(layering_upward PRIVATE teleop::math)
add_library(layering_control OBJECT EXCLUDE_FROM_ALL upward_include.cpp)
target_link_libraries(layering_control PRIVATE teleop::vehicle)
add_test(NAME layering_upward_include_fails
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_upward)
set_tests_properties(layering_upward_include_fails PROPERTIES
  PASS_REGULAR_EXPRESSION "vehicle/vehicle_core.hpp: No such file or directory")
add_test(NAME layering_control_builds
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_control)
# Both run the build tool on this build tree: never side by side.
set_tests_properties(layering_upward_include_fails layering_control_builds PROPERTIES
  LABELS unit TIMEOUT 120 RESOURCE_LOCK teleop_build_tree)
