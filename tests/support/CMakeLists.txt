add_library(teleop_test_support STATIC process.cpp wait.cpp)
target_include_directories(teleop_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The ready file's format (services/common/ready_file.hpp) is the services' own.
target_link_libraries(teleop_test_support PUBLIC teleop::service)
target_compile_options(teleop_test_support PRIVATE ${TELEOP_WARNINGS})
add_library(teleop::test_support ALIAS teleop_test_support)
