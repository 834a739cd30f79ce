add_library(teleop_test_support STATIC process.cpp)
target_include_directories(teleop_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(teleop_test_support PRIVATE ${TELEOP_WARNINGS})
add_library(teleop::test_support ALIAS teleop_test_support)
