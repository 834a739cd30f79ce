add_executable(teleop-linkcheck main.cpp)
target_link_libraries(teleop-linkcheck PRIVATE teleop::transport teleop::stats teleop::config teleop::service teleop::link CLI11::CLI11)
target_compile_options(teleop-linkcheck PRIVATE ${TELEOP_WARNINGS})
install(TARGETS teleop-linkcheck RUNTIME DESTINATION bin COMPONENT tools)

if(TELEOP_BUILD_TESTS)
  # Two processes over DDS (domain 171), ~6 s: lost % at a 1 s round trip with loss.
  teleop_add_gtest(linkcheck_test SOURCES test/linkcheck_test.cpp
                   LIBS teleop::config teleop::test_support LABELS integration dds TIMEOUT 120)
  add_dependencies(linkcheck_test teleop-linkcheck)
endif()
