# Coupling suite: the decoupling aids against the paper's plain method, in lockstep.
add_library(teleop_coupling_eval STATIC coupling_eval.cpp)
target_link_libraries(teleop_coupling_eval PUBLIC teleop::node)
target_include_directories(teleop_coupling_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(teleop_coupling_eval PRIVATE
                           TELEOP_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
target_compile_options(teleop_coupling_eval PRIVATE ${TELEOP_WARNINGS})

# The full table (seeds x trials x methods) and the CSVs for plot_coupling.py; not a test.
add_executable(coupling_eval coupling_eval_main.cpp)
target_link_libraries(coupling_eval PRIVATE teleop_coupling_eval)
target_compile_options(coupling_eval PRIVATE ${TELEOP_WARNINGS})

teleop_add_gtest(coupling_acceptance_test SOURCES coupling_acceptance_test.cpp
                 LIBS teleop_coupling_eval LABELS integration coupling TIMEOUT 120)
