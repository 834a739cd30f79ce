# Latency suite (tests/latency/README.md). The suite itself is a benchmark run by hand
# (run_latency_suite.sh, ~4 min); CI only checks that its tools run and give numbers for
# one pair (< 30 s).
add_test(NAME latency_suite_smoke
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/latency_smoke_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(latency_suite_smoke PROPERTIES LABELS "latency;dds" TIMEOUT 60)
