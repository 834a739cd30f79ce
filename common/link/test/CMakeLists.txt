teleop_add_gtest(link_impairment_model_test SOURCES impairment_model_test.cpp
  LIBS teleop::link teleop::alloc_guard TIMEOUT 60)
teleop_add_gtest(link_impaired_endpoints_test SOURCES impaired_endpoints_test.cpp schedule_start_test.cpp
  LIBS teleop::link teleop::stats teleop::test_support TIMEOUT 60)
